<?xml version="1.0"?>
<!-- A Mitsuba 0.6 file, upgraded as Mitsuba 3 reads it: camelCase names (maxDepth,
     fovAxis, nearClip, sampleCount, intIOR, toWorld), spectra given as
     wavelength:value pairs and as constants, a diffuse BSDF's diffuseReflectance. -->
<scene version="0.6.0">
    <integrator type="path">
        <integer name="maxDepth" value="6"/>
        <integer name="rrDepth" value="3"/>
    </integrator>
    <sensor type="perspective">
        <string name="fovAxis" value="y"/>
        <float name="fov" value="45"/>
        <float name="nearClip" value="0.01"/>
        <float name="farClip" value="100"/>
        <transform name="toWorld">
            <lookat origin="0, 1.2, 4.5" target="0, 0.4, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sampleCount" value="64"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="48"/>
            <integer name="height" value="36"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <bsdf type="diffuse" id="floor">
        <spectrum name="diffuseReflectance" value="400:0.2, 500:0.6, 600:0.7, 700:0.4"/>
    </bsdf>
    <bsdf type="diffuse" id="grey">
        <spectrum name="reflectance" value="0.5"/>
    </bsdf>
    <bsdf type="dielectric" id="glass">
        <float name="intIOR" value="1.5"/>
        <float name="extIOR" value="1.0"/>
    </bsdf>
    <shape type="rectangle">
        <transform name="toWorld"><scale value="3"/><rotate x="1" angle="-90"/></transform>
        <ref id="floor"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="-0.7" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <ref id="grey"/>
    </shape>
    <shape type="sphere">
        <point name="center" x="0.7" y="0.5" z="0.2"/>
        <float name="radius" value="0.5"/>
        <ref id="glass"/>
    </shape>
    <shape type="rectangle">
        <transform name="toWorld"><scale value="0.8"/><rotate x="1" angle="90"/><translate y="2.5"/></transform>
        <emitter type="area">
            <spectrum name="radiance" value="400:6, 500:8, 600:9, 700:9"/>
        </emitter>
    </shape>
</scene>
