<?xml version="1.0"?>
<!-- Mitsuba's direct integrator (one emitter sample, two BSDF samples, power heuristic) on
     a GGX rough conductor and a diffuse floor, lit by an area light and a point light.
     (Mitsuba 3.9.1 counts a point light emitter_samples times, not once: with more than
     one emitter sample it is brighter than the light's intensity gives; mcrt is not.) -->
<scene version="3.0.0">
    <integrator type="direct">
        <integer name="emitter_samples" value="1"/>
        <integer name="bsdf_samples" value="2"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="50"/>
        <string name="fov_axis" value="x"/>
        <transform name="to_world">
            <lookat origin="0, 2, 4" target="0, 0.3, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="stratified"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="32"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <bsdf type="roughconductor" id="metal">
        <string name="material" value="none"/>
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.25"/>
        <rgb name="specular_reflectance" value="0.9, 0.7, 0.4"/>
    </bsdf>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.5, 0.5"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0, 0.6, 0"/>
        <float name="radius" value="0.6"/>
        <ref id="metal"/>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale x="0.6" y="0.4"/><rotate x="1" angle="120"/><translate x="-1" y="2" z="1"/></transform>
        <emitter type="area"><rgb name="radiance" value="8, 7, 6"/></emitter>
    </shape>
    <emitter type="point">
        <point name="position" value="1.5, 1.5, -0.5"/>
        <rgb name="intensity" value="3, 3, 4"/>
    </emitter>
</scene>
