<?xml version="1.0"?>
<!-- A projector throwing tiles.png onto a wall and floor (fov on y), a second by its focal
     length, and a spot light whose beam carries the same image, turned by its to_world,
     over a sphere and a rough plastic floor. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world">
            <lookat origin="0, 1.6, 4" target="0, 0.7, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <texture type="bitmap" id="tiles">
        <string name="filename" value="tiles.png"/>
        <string name="filter_type" value="nearest"/>
    </texture>
    <emitter type="constant"><rgb name="radiance" value="0.05, 0.05, 0.06"/></emitter>
    <emitter type="projector">
        <transform name="to_world"><lookat origin="-1.5, 1.8, 2.5" target="0.2, 0.9, -1" up="0, 1, 0"/></transform>
        <ref name="irradiance" id="tiles"/>
        <float name="fov" value="35"/>
        <string name="fov_axis" value="y"/>
        <float name="scale" value="3"/>
    </emitter>
    <emitter type="projector">
        <transform name="to_world"><lookat origin="1.8, 2.5, 1.5" target="0.8, 0, -0.2" up="0, 1, 0"/></transform>
        <texture type="checkerboard" name="irradiance">
            <rgb name="color0" value="0.9, 0.3, 0.1"/>
            <rgb name="color1" value="0.1, 0.2, 0.9"/>
            <transform name="to_uv"><scale value="3"/></transform>
        </texture>
        <string name="focal_length" value="35mm"/>
        <float name="scale" value="0.5"/>
    </emitter>
    <emitter type="spot">
        <transform name="to_world"><lookat origin="-0.3, 2.8, 0.8" target="-0.6, 0, -0.3" up="1, 0, 1"/></transform>
        <rgb name="intensity" value="14, 13, 12"/>
        <float name="cutoff_angle" value="28"/>
        <float name="beam_width" value="20"/>
        <ref name="texture" id="tiles"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="roughplastic"><rgb name="diffuse_reflectance" value="0.6, 0.6, 0.6"/><float name="alpha" value="0.3"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><translate y="1" z="-1.2"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.7, 0.7"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.3, 0.4, -0.2"/>
        <float name="radius" value="0.4"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.8, 0.8"/></bsdf>
    </shape>
</scene>
