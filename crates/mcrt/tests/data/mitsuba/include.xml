<?xml version="1.0"?>
<!-- Defaults, $name substitution (also in a plugin's type), includes (a nested one found
     from this folder), references by id with and without a name. -->
<scene version="3.0.0">
    <default name="integrator" value="path"/>
    <default name="wall" value="0.6, 0.5, 0.4"/>
    <default name="power" value="30"/>
    <default name="spp" value="64"/>
    <integrator type="$integrator">
        <integer name="max_depth" value="4"/>
        <boolean name="hide_emitters" value="false"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="70"/>
        <transform name="to_world">
            <translate z="-1.8"/>
            <rotate y="1" angle="180"/>
            <translate y="1"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="40"/>
            <integer name="height" value="40"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <include filename="parts/materials.xml"/>
    <shape type="cube">
        <transform name="to_world"><scale value="2"/><translate y="1"/></transform>
        <boolean name="flip_normals" value="true"/>
        <ref name="bsdf" id="wall"/>
    </shape>
    <shape type="obj">
        <string name="filename" value="icosahedron.obj"/>
        <transform name="to_world"><scale value="0.5"/><rotate y="1" angle="30"/><translate y="0.5"/></transform>
        <ref id="wall"/>
    </shape>
</scene>
