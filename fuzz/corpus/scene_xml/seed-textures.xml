<?xml version="1.0"?>
<!-- Textures: a bitmap on an OBJ with texture coordinates and shading normals (bilinear,
     repeat), on a turned sphere (nearest, mirror, by reference) and on a cube (clamp),
     checkerboards with to_uv on a rectangle and on a rough conductor's reflectance, and a
     raw grey bitmap as that conductor's roughness. -->
<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0, 2.2, 4.5" target="0, 0.4, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/>
            <rfilter type="box"/></film>
    </sensor>
    <texture type="bitmap" id="tiles">
        <string name="filename" value="tex.png"/>
        <string name="filter_type" value="nearest"/>
        <string name="wrap_mode" value="mirror"/>
        <transform name="to_uv"><scale x="3" y="2"/></transform>
    </texture>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.8, 0.7, 0.6"/>
                <float name="color1" value="0.15"/>
                <transform name="to_uv"><scale x="6" y="6"/><translate x="0.1" y="0.3"/></transform>
            </texture>
        </bsdf>
    </shape>
    <shape type="obj">
        <string name="filename" value="mesh.obj"/>
        <transform name="to_world"><scale value="0.6"/><translate x="-1.2" y="0.6" z="0"/></transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="tex.png"/>
                <transform name="to_uv"><scale x="2" y="1"/></transform>
            </texture>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0, 0, 0"/>
        <float name="radius" value="0.5"/>
        <transform name="to_world"><rotate z="1" angle="30"/><rotate x="1" angle="-60"/><translate x="0.2" y="0.5" z="0.8"/></transform>
        <bsdf type="diffuse"><ref name="reflectance" id="tiles"/></bsdf>
    </shape>
    <shape type="cube">
        <transform name="to_world"><scale value="0.4"/><rotate y="1" angle="25"/><translate x="1.3" y="0.4" z="-0.4"/></transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="tex.png"/>
                <string name="wrap_mode" value="clamp"/>
                <transform name="to_uv"><scale x="1.6" y="1.6"/><translate x="-0.3" y="-0.3"/></transform>
            </texture>
        </bsdf>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="0.7"/><rotate x="1" angle="-20"/><translate x="0" y="0.75" z="-1.5"/></transform>
        <bsdf type="roughconductor">
            <string name="material" value="none"/>
            <string name="distribution" value="ggx"/>
            <texture type="bitmap" name="alpha">
                <string name="filename" value="tex.png"/>
                <boolean name="raw" value="true"/>
                <string name="filter_type" value="nearest"/>
            </texture>
            <texture type="checkerboard" name="specular_reflectance">
                <rgb name="color0" value="0.9, 0.8, 0.3"/>
                <rgb name="color1" value="0.4, 0.6, 0.9"/>
                <transform name="to_uv"><scale x="2" y="8"/></transform>
            </texture>
        </bsdf>
    </shape>
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>
