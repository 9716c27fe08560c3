<?xml version="1.0"?>
<!-- Area lights with textured radiance: a bitmap on a rectangle (by reference) and on an OBJ
     with texture coordinates, checkerboards on a turned sphere (sampled by solid angle) and
     on a disk, over a floor. (Not on a cube: Mitsuba samples a textured emitter through its
     texture coordinates, and a cube's six faces share them; see docs/mitsuba.md.) -->
<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="55"/>
        <transform name="to_world"><lookat origin="0, 2.2, 4.5" target="0, 0.6, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/>
            <rfilter type="box"/></film>
    </sensor>
    <texture type="bitmap" id="tiles"><string name="filename" value="tiles.png"/></texture>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.8" y="0.5" z="1"/><rotate x="1" angle="20"/><translate x="-1.2" y="1" z="-1"/></transform>
        <emitter type="area"><ref name="radiance" id="tiles"/></emitter>
    </shape>
    <shape type="obj">
        <string name="filename" value="uvsphere.obj"/>
        <transform name="to_world"><scale value="0.4"/><translate x="1.2" y="0.5" z="-0.6"/></transform>
        <emitter type="area">
            <texture type="bitmap" name="radiance"><string name="filename" value="tiles.png"/>
                <string name="filter_type" value="nearest"/></texture>
        </emitter>
    </shape>
    <shape type="sphere">
        <float name="radius" value="0.35"/>
        <transform name="to_world"><rotate x="1" angle="-70"/><translate x="0" y="0.4" z="0.4"/></transform>
        <emitter type="area">
            <texture type="checkerboard" name="radiance">
                <rgb name="color0" value="1, 0.8, 0.2"/><rgb name="color1" value="0.1, 0.4, 1"/>
                <transform name="to_uv"><scale x="6" y="3"/></transform>
            </texture>
        </emitter>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="0.3"/><rotate x="1" angle="-60"/><translate x="-0.8" y="0.35" z="0.6"/></transform>
        <emitter type="area">
            <texture type="checkerboard" name="radiance">
                <rgb name="color0" value="1, 1, 0.8"/><float name="color1" value="0.2"/>
                <transform name="to_uv"><scale x="3" y="4"/></transform>
            </texture>
        </emitter>
    </shape>
</scene>
