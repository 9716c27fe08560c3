<?xml version="1.0"?>
<!-- The built-in `materials` scene (scenes/materials.toml) in Mitsuba 3's format, for
     side-by-side images and speed (scripts/materials_vs_mitsuba.sh). Mitsuba has no Phong
     model: the second sphere is a GGX rough plastic of the same colour here. -->
<scene version="3.0.0">
    <default name="spp" value="64"/>
    <default name="width" value="400"/>
    <default name="height" value="300"/>
    <integrator type="path"><integer name="max_depth" value="8"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 4.2, 5.6" target="0, 0.2, -0.2" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="$width"/>
            <integer name="height" value="$height"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="0.12, 0.13, 0.16"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="8"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.45"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="1.6" y="1" z="1"/><rotate x="1" angle="90"/><translate x="0.8" y="3.5" z="1.2"/></transform>
        <emitter type="area"><rgb name="radiance" value="6, 5.6, 5.2"/></emitter>
    </shape>
    <!-- diffuse -->
    <shape type="sphere">
        <point name="center" value="-1.8, 0.45, -1.3"/>
        <float name="radius" value="0.45"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.65, 0.6, 0.5"/></bsdf>
    </shape>
    <!-- phong -->
    <shape type="sphere">
        <point name="center" value="-0.6, 0.45, -1.3"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughplastic"><string name="distribution" value="ggx"/><float name="alpha" value="0.12"/><rgb name="diffuse_reflectance" value="0.5, 0.15, 0.1"/></bsdf>
    </shape>
    <!-- mirror -->
    <shape type="sphere">
        <point name="center" value="0.6, 0.45, -1.3"/>
        <float name="radius" value="0.45"/>
        <bsdf type="conductor"><rgb name="specular_reflectance" value="0.9"/></bsdf>
    </shape>
    <!-- gold -->
    <shape type="sphere">
        <point name="center" value="1.8, 0.45, -1.3"/>
        <float name="radius" value="0.45"/>
        <bsdf type="conductor"><string name="material" value="Au"/></bsdf>
    </shape>
    <!-- copper -->
    <shape type="sphere">
        <point name="center" value="-1.8, 0.45, -0.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughconductor"><string name="distribution" value="beckmann"/><float name="alpha" value="0.2"/><string name="material" value="Cu"/></bsdf>
    </shape>
    <!-- aluminium -->
    <shape type="sphere">
        <point name="center" value="-0.6, 0.45, -0.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="0.35"/><string name="material" value="Al"/></bsdf>
    </shape>
    <!-- glass -->
    <shape type="sphere">
        <point name="center" value="0.6, 0.45, -0.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="dielectric"><float name="int_ior" value="1.5"/></bsdf>
    </shape>
    <!-- frosted -->
    <shape type="sphere">
        <point name="center" value="1.8, 0.45, -0.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughdielectric"><string name="distribution" value="ggx"/><float name="alpha" value="0.2"/><float name="int_ior" value="1.5"/></bsdf>
    </shape>
    <!-- plastic -->
    <shape type="sphere">
        <point name="center" value="-1.8, 0.45, 1.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.7, 0.1, 0.08"/></bsdf>
    </shape>
    <!-- satin -->
    <shape type="sphere">
        <point name="center" value="-0.6, 0.45, 1.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughplastic"><string name="distribution" value="beckmann"/><float name="alpha" value="0.15"/><rgb name="diffuse_reflectance" value="0.1, 0.25, 0.7"/><boolean name="nonlinear" value="true"/></bsdf>
    </shape>
    <!-- rubber -->
    <shape type="sphere">
        <point name="center" value="0.6, 0.45, 1.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughplastic"><string name="distribution" value="ggx"/><float name="alpha" value="0.5"/><rgb name="diffuse_reflectance" value="0.15, 0.5, 0.2"/></bsdf>
    </shape>
    <!-- soap -->
    <shape type="sphere">
        <point name="center" value="1.8, 0.45, 1.1"/>
        <float name="radius" value="0.45"/>
        <bsdf type="thindielectric"><float name="int_ior" value="1.33"/></bsdf>
    </shape>
</scene>
