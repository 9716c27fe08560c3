<?xml version="1.0"?>
<!-- An orthographic camera (its to_world scale sets the view), a gaussian filter with its
     own stddev, and Mitsuba's multijitter sampler (mapped to mcrt's stratified). -->
<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="4"/></integrator>
    <sensor type="orthographic">
        <transform name="to_world">
            <scale x="1.6" y="1.2"/>
            <lookat origin="2, 3, 3" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="multijitter"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="36"/>
            <rfilter type="gaussian"><float name="stddev" value="0.4"/></rfilter>
        </film>
    </sensor>
    <shape type="cube">
        <transform name="to_world"><scale value="0.5"/><rotate y="1" angle="25"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.3"/></bsdf>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="2"/><rotate x="1" angle="-90"/><translate y="-0.5"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.4"/></bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.5"/><rotate x="1" angle="90"/><translate x="1" y="2.5"/></transform>
        <emitter type="area"><rgb name="radiance" value="20"/></emitter>
    </shape>
    <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
</scene>
