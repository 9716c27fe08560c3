<?xml version="1.0"?>
<!-- Bump maps (height.png: ridges along u and round bumps) on a floor rectangle, tiled by
     to_uv, on an analytic sphere under a rough plastic, on an OBJ sphere with texture
     coordinates under a rough conductor, and on a disk with a negative scale and without
     the shadowing term, under an area light. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 2.2, 3.8" target="0, 0.4, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <texture type="bitmap" id="height">
        <string name="filename" value="height.png"/>
        <boolean name="raw" value="true"/>
    </texture>
    <emitter type="constant"><rgb name="radiance" value="0.2, 0.22, 0.25"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.7"/><rotate x="1" angle="90"/><rotate y="1" angle="30"/><translate x="-0.6" y="2.5" z="0.8"/></transform>
        <emitter type="area"><rgb name="radiance" value="8, 7.5, 7"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="bumpmap">
            <texture type="bitmap">
                <string name="filename" value="height.png"/>
                <boolean name="raw" value="true"/>
                <transform name="to_uv"><scale value="4"/></transform>
            </texture>
            <float name="scale" value="0.3"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.55, 0.5, 0.45"/></bsdf>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="-0.9, 0.5, 0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="bumpmap">
            <ref id="height"/>
            <float name="scale" value="0.05"/>
            <bsdf type="roughplastic">
                <rgb name="diffuse_reflectance" value="0.7, 0.3, 0.1"/>
                <float name="alpha" value="0.1"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="obj">
        <string name="filename" value="uvsphere.obj"/>
        <transform name="to_world"><scale value="0.5"/><rotate y="1" angle="40"/><translate x="0.35" y="0.5" z="0.1"/></transform>
        <bsdf type="bumpmap">
            <ref id="height"/>
            <float name="scale" value="0.04"/>
            <bsdf type="roughconductor">
                <string name="material" value="Al"/>
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.15"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="0.45"/><rotate y="1" angle="-40"/><translate x="1.3" y="0.5" z="-0.2"/></transform>
        <bsdf type="bumpmap">
            <ref id="height"/>
            <float name="scale" value="-0.03"/>
            <boolean name="use_shadowing_function" value="false"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.6, 0.2"/></bsdf>
        </bsdf>
    </shape>
</scene>
