<?xml version="1.0"?>
<!-- Mitsuba's adapters: a blendbsdf whose weight is a checkerboard (red diffuse and rough
     gold), a leaf-like card cut out by a checkerboard mask, a half-transparent two-sided
     card (a mask around a twosided), a null sphere that must not show, and a blend inside a
     twosided, under an area light and a sky. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="12"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 2.4, 4.2" target="0, 0.4, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="0.25, 0.27, 0.3"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.8"/><rotate x="1" angle="90"/><translate x="0.4" y="2.6" z="0.6"/></transform>
        <emitter type="area"><rgb name="radiance" value="7, 6.5, 6"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.5, 0.5"/></bsdf>
    </shape>
    <!-- a blend whose weight follows a checkerboard -->
    <shape type="sphere">
        <point name="center" value="-0.9, 0.5, 0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="blendbsdf">
            <texture type="checkerboard" name="weight">
                <float name="color0" value="0.15"/>
                <float name="color1" value="0.85"/>
                <transform name="to_uv"><scale x="6" y="3"/></transform>
            </texture>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.15, 0.1"/></bsdf>
            <bsdf type="roughconductor">
                <string name="material" value="Au"/>
                <string name="distribution" value="ggx"/>
                <float name="alpha" value="0.2"/>
            </bsdf>
        </bsdf>
    </shape>
    <!-- a card with holes: a checkerboard opacity of 0 and 1, in front of a white sphere -->
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.5"/><translate x="0.3" y="0.55" z="0.8"/></transform>
        <bsdf type="mask">
            <texture type="checkerboard" name="opacity">
                <float name="color0" value="0"/>
                <float name="color1" value="1"/>
                <transform name="to_uv"><scale value="4"/></transform>
            </texture>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.1, 0.6, 0.15"/></bsdf>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.3, 0.4, 0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf>
    </shape>
    <!-- half transparent, seen from both sides -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.45" y="0.6" z="1"/><rotate y="1" angle="-50"/><translate x="1.3" y="0.6" z="0.1"/></transform>
        <bsdf type="mask">
            <float name="opacity" value="0.5"/>
            <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.3, 0.8"/></bsdf></bsdf>
        </bsdf>
    </shape>
    <!-- invisible: it must neither show nor cast a shadow -->
    <shape type="sphere">
        <point name="center" value="0.3, 1.4, 0.3"/>
        <float name="radius" value="0.35"/>
        <bsdf type="null"/>
    </shape>
    <!-- a blend inside a two-sided material, seen from behind through the other card -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.5" y="0.35" z="1"/><rotate x="1" angle="-20"/><translate x="-0.2" y="0.35" z="-0.9"/></transform>
        <bsdf type="twosided">
            <bsdf type="blendbsdf">
                <float name="weight" value="0.4"/>
                <bsdf type="diffuse"><rgb name="reflectance" value="0.9, 0.8, 0.2"/></bsdf>
                <bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.1, 0.1, 0.4"/></bsdf>
            </bsdf>
        </bsdf>
    </shape>
</scene>
