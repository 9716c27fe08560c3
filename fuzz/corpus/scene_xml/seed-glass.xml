<?xml version="1.0"?>
<!-- Named indices of refraction (water inside, air outside), a mirror (conductor with
     material none), an OBJ mesh, a constant environment and a point light. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="10"/>
        <integer name="rr_depth" value="4"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <string name="fov_axis" value="smaller"/>
        <transform name="to_world">
            <lookat origin="0, 1.5, 5" target="0, 0.5, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="32"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="0.3, 0.35, 0.4"/></emitter>
    <emitter type="point">
        <transform name="to_world"><translate x="-1" y="3" z="2"/></transform>
        <spectrum name="intensity" value="15"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.5, 0.3"/></bsdf>
    </shape>
    <shape type="obj">
        <string name="filename" value="mesh.obj"/>
        <transform name="to_world"><scale value="0.6"/><translate x="-0.8" y="0.6"/></transform>
        <bsdf type="dielectric">
            <string name="int_ior" value="water"/>
            <string name="ext_ior" value="air"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.8, 0.5, -0.3"/>
        <float name="radius" value="0.5"/>
        <bsdf type="conductor">
            <string name="material" value="none"/>
            <rgb name="specular_reflectance" value="0.8, 0.8, 0.9"/>
        </bsdf>
    </shape>
</scene>
