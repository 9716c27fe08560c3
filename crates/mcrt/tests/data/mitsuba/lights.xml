<?xml version="1.0"?>
<!-- A spot light placed by a lookat (its beam's soft edge on the floor) and a directional
     sun given by its direction, over a diffuse floor, a plastic and a rough metal sphere,
     under a dim constant sky. -->
<scene version="3.0.0">
    <integrator type="path">
        <integer name="max_depth" value="6"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world">
            <lookat origin="0, 3, 4" target="0, 0.3, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="64"/>
            <integer name="height" value="48"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="constant"><rgb name="radiance" value="0.05, 0.06, 0.08"/></emitter>
    <emitter type="spot">
        <transform name="to_world"><lookat origin="-1.5, 3, 1" target="-0.4, 0, 0" up="0, 1, 0"/></transform>
        <rgb name="intensity" value="30, 26, 20"/>
        <float name="cutoff_angle" value="30"/>
        <float name="beam_width" value="18"/>
    </emitter>
    <emitter type="directional">
        <vector name="direction" value="0.6, -1, -0.4"/>
        <rgb name="irradiance" value="1.2, 1.3, 1.6"/>
    </emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.5, 0.5"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="-0.6, 0.5, 0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="plastic"><rgb name="diffuse_reflectance" value="0.2, 0.5, 0.8"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.7, 0.45, 0.2"/>
        <float name="radius" value="0.45"/>
        <bsdf type="roughconductor"><string name="material" value="Cr"/><float name="alpha" value="0.15"/></bsdf>
    </shape>
</scene>
