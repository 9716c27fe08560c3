<?xml version="1.0"?>
<!-- Cylinders: a glowing tube (an area emitter, sampled by area) above a checkerboard
     cylinder placed by p0, p1 and radius, a cylinder stretched along its axis by to_world,
     and one seen from inside (flip_normals), on a floor. -->
<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world"><lookat origin="0.5, 2.5, 4" target="0, 0.5, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/>
            <rfilter type="box"/></film>
    </sensor>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.55"/></bsdf>
    </shape>
    <shape type="cylinder">
        <point name="p0" value="-2, 2, -0.5"/>
        <point name="p1" value="2, 2.2, -0.5"/>
        <float name="radius" value="0.08"/>
        <emitter type="area"><rgb name="radiance" value="6, 5, 4"/></emitter>
    </shape>
    <shape type="cylinder">
        <point name="p0" value="-1, 0, 0"/>
        <point name="p1" value="-1, 1.2, 0.2"/>
        <float name="radius" value="0.4"/>
        <bsdf type="diffuse">
            <texture type="checkerboard" name="reflectance">
                <rgb name="color0" value="0.8, 0.3, 0.2"/>
                <rgb name="color1" value="0.2, 0.5, 0.8"/>
                <transform name="to_uv"><scale x="8" y="3"/></transform>
            </texture>
        </bsdf>
    </shape>
    <shape type="cylinder">
        <transform name="to_world"><scale x="0.3" y="0.3" z="0.9"/><rotate x="1" angle="-90"/><translate x="0.4" y="0" z="0.6"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.7, 0.3"/></bsdf>
    </shape>
    <shape type="cylinder">
        <float name="radius" value="0.5"/>
        <boolean name="flip_normals" value="true"/>
        <transform name="to_world"><rotate x="1" angle="-90"/><scale x="1" y="0.6" z="1"/><translate x="1.3" y="0" z="-0.6"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8"/></bsdf>
    </shape>
    <emitter type="constant"><rgb name="radiance" value="0.3"/></emitter>
</scene>
