<?xml version="1.0"?>
<!-- Instancing: a shapegroup (a textured OBJ with shading normals, and a cube) placed five
     times by translations, rotations and uniform and unequal scales; beside the instances,
     an ordinary sphere that one of them partly hides. -->
<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="50"/>
        <transform name="to_world"><lookat origin="0, 2.5, 5" target="0, 0.5, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/>
            <rfilter type="box"/></film>
    </sensor>
    <bsdf type="diffuse" id="orange"><rgb name="reflectance" value="0.8, 0.45, 0.1"/></bsdf>
    <shape type="shapegroup" id="thing">
        <shape type="obj">
            <string name="filename" value="mesh.obj"/>
            <transform name="to_world"><scale value="0.5"/><translate y="0.5"/></transform>
            <bsdf type="diffuse">
                <texture type="bitmap" name="reflectance"><string name="filename" value="tex.png"/></texture>
            </bsdf>
        </shape>
        <shape type="cube">
            <transform name="to_world"><scale value="0.2"/><translate x="0.6" y="0.2"/></transform>
            <ref id="orange"/>
        </shape>
    </shape>
    <shape type="instance"><ref id="thing"/></shape>
    <shape type="instance"><ref id="thing"/>
        <transform name="to_world"><rotate y="1" angle="60"/><translate x="-1.6" z="-0.5"/></transform></shape>
    <shape type="instance"><ref id="thing"/>
        <transform name="to_world"><scale x="1.6" y="0.7" z="1"/><translate x="1.5" z="-0.3"/></transform></shape>
    <shape type="instance"><ref id="thing"/>
        <transform name="to_world"><scale value="0.6"/><rotate x="1" angle="30"/><translate x="-0.6" y="0" z="1.3"/></transform></shape>
    <shape type="instance"><ref id="thing"/>
        <transform name="to_world"><rotate z="1" angle="-25"/><translate x="0.8" y="0.1" z="1.4"/></transform></shape>
    <shape type="sphere"><point name="center" value="0.3, 0.4, -1.2"/><float name="radius" value="0.4"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.6, 0.8"/></bsdf></shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
    </shape>
    <emitter type="constant"><rgb name="radiance" value="1"/></emitter>
</scene>
