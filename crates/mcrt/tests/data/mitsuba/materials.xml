<?xml version="1.0"?>
<!-- The BSDFs of the materials work, side by side under an area light and a constant sky:
     a gold conductor by name, an anisotropic Beckmann copper (its roughness along the
     sphere's dp/du, as Mitsuba orients it), frosted GGX glass, a smooth
     red plastic, a nonlinear blue rough plastic (Beckmann by default), a thin dielectric
     pane and eta / k given as spectra. A two-sided card shows its back. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="8"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="42"/>
        <transform name="to_world">
            <lookat origin="0, 3.6, 3.6" target="0, 0.2, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="0.3, 0.32, 0.36"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="1.2"/><rotate x="1" angle="90"/><translate x="0.5" y="3" z="0.8"/></transform>
        <emitter type="area"><rgb name="radiance" value="6, 5.5, 5"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="5"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.45, 0.45, 0.45"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="-1.1, 0.45, -0.6"/>
        <float name="radius" value="0.45"/>
        <bsdf type="conductor"><string name="material" value="Au"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0, 0.45, -0.6"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <string name="distribution" value="beckmann"/>
            <float name="alpha_u" value="0.05"/>
            <float name="alpha_v" value="0.35"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="1.1, 0.45, -0.6"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
            <string name="int_ior" value="bk7"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="-1.1, 0.45, 0.6"/>
        <float name="radius" value="0.45"/>
        <bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.7, 0.1, 0.08"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0, 0.45, 0.6"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughplastic">
            <rgb name="diffuse_reflectance" value="0.1, 0.25, 0.7"/>
            <float name="alpha" value="0.15"/>
            <boolean name="nonlinear" value="true"/>
        </bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="1.1, 0.45, 0.6"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.3"/>
            <spectrum name="eta" value="0.2"/>
            <spectrum name="k" value="3.0"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.4" y="0.35"/><rotate y="1" angle="25"/><translate x="0.55" y="0.36" z="0.0"/></transform>
        <bsdf type="thindielectric"><float name="int_ior" value="1.6"/></bsdf>
    </shape>
    <!-- a card turned away from the camera: two-sided, its back a different BSDF -->
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.35" y="0.3"/><rotate y="1" angle="160"/><translate x="-0.55" y="0.3" z="1.3"/></transform>
        <bsdf type="twosided">
            <bsdf type="diffuse"><rgb name="reflectance" value="0.9, 0.9, 0.1"/></bsdf>
            <bsdf type="roughplastic"><string name="distribution" value="ggx"/><rgb name="diffuse_reflectance" value="0.1, 0.6, 0.2"/></bsdf>
        </bsdf>
    </shape>
</scene>
