<?xml version="1.0"?>
<!-- Mesh files: a binary big-endian PLY without normals (Mitsuba and mcrt compute smooth
     vertex normals) and a shape picked by shape_index from a Mitsuba serialized file, with
     Mitsuba's default reconstruction filter (gaussian: no rfilter given). -->
<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0.5, 1.5, 5" target="0, 0.3, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="32"/>
        </film>
    </sensor>
    <shape type="ply">
        <string name="filename" value="bumpy.ply"/>
        <transform name="to_world"><scale value="0.8"/><translate x="-0.4" y="0.8"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.4, 0.2"/></bsdf>
    </shape>
    <shape type="serialized">
        <string name="filename" value="two_shapes.serialized"/>
        <integer name="shape_index" value="1"/>
        <transform name="to_world"><translate z="-2"/><scale value="2"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
    </shape>
    <emitter type="point"><point name="position" value="2, 3, 2"/><rgb name="intensity" value="20"/></emitter>
    <emitter type="constant"><rgb name="radiance" value="0.2"/></emitter>
</scene>
