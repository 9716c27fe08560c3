<?xml version="1.0"?>
<!-- Mesh attributes as textures (mesh_attribute): vertex colours interpolated across the
     triangles, a one-component vertex attribute scaled as a blend's weight, and a per-face
     attribute as a grey; three squares of one PLY file. -->
<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0, 1.5, 6" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="32"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="ply">
        <string name="filename" value="attributes.ply"/>
        <transform name="to_world"><rotate y="1" angle="20"/><translate x="-2.1"/></transform>
        <bsdf type="diffuse"><texture type="mesh_attribute" name="reflectance"><string name="name" value="vertex_color"/></texture></bsdf>
    </shape>
    <shape type="ply">
        <string name="filename" value="attributes.ply"/>
        <bsdf type="blendbsdf">
            <texture type="mesh_attribute" name="weight">
                <string name="name" value="vertex_q"/>
                <float name="scale" value="0.9"/>
            </texture>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.3, 0.1"/></bsdf>
            <bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.2"/></bsdf>
        </bsdf>
    </shape>
    <shape type="ply">
        <string name="filename" value="attributes.ply"/>
        <transform name="to_world"><rotate y="1" angle="-20"/><translate x="2.1"/></transform>
        <bsdf type="diffuse"><texture type="mesh_attribute" name="reflectance"><string name="name" value="face_weight"/></texture></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="6" y="3"/><rotate x="1" angle="-90"/><translate y="-1.2" z="1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" x="1" y="4" z="4"/>
        <float name="radius" value="0.5"/>
        <emitter type="area"><rgb name="radiance" value="12"/></emitter>
    </shape>
    <emitter type="constant"><rgb name="radiance" value="0.3"/></emitter>
</scene>
