<?xml version="1.0"?>
<!-- An environment map turned by to_world, seen directly and lighting a diffuse and a
     mirror sphere: Mitsuba's orientation and bilinear lookup. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="5"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="60"/>
        <transform name="to_world">
            <lookat origin="0.5, 0.6, 3" target="0, 0.2, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="32"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="envmap">
        <string name="filename" value="sky.exr"/>
        <float name="scale" value="1.5"/>
        <transform name="to_world">
            <rotate y="1" angle="120"/>
            <rotate x="1" angle="10"/>
        </transform>
    </emitter>
    <shape type="sphere">
        <point name="center" value="-0.6, 0.2, 0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.7, 0.6"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.6, 0.2, 0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="conductor"/>
    </shape>
    <shape type="disk">
        <transform name="to_world"><scale value="2"/><rotate x="1" angle="-90"/><translate y="-0.3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.4"/></bsdf>
    </shape>
</scene>
