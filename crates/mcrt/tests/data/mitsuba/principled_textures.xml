<?xml version="1.0"?>
<!-- principled and principledthin with textured weights (a raw grey bitmap, rough.png, read
     as a scalar): a clear coat and its gloss, an anisotropic metal, a sheen with a tinted
     specular, a glass whose spec_trans is textured, and a thin sheet with textured flatness
     and sheen, under an area light and a sky. -->
<scene version="3.0.0">
    <integrator type="path"><integer name="max_depth" value="10"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="45"/>
        <transform name="to_world"><lookat origin="0, 2.6, 3.9" target="0, 0.3, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
        <film type="hdrfilm"><integer name="width" value="64"/><integer name="height" value="48"/><rfilter type="box"/></film>
    </sensor>
    <texture type="bitmap" id="grey"><string name="filename" value="rough.png"/><boolean name="raw" value="true"/><string name="filter_type" value="nearest"/></texture>
    <emitter type="constant"><rgb name="radiance" value="0.25, 0.27, 0.3"/></emitter>
    <shape type="rectangle">
        <transform name="to_world"><scale value="0.8"/><rotate x="1" angle="90"/><translate x="0.5" y="2.8" z="0.9"/></transform>
        <emitter type="area"><rgb name="radiance" value="7, 6.5, 6"/></emitter>
    </shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="4"/><rotate x="1" angle="-90"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.45, 0.45, 0.45"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="-1.2, 0.45, -0.5"/>
        <float name="radius" value="0.45"/>
        <bsdf type="principled"><rgb name="base_color" value="0.2, 0.4, 0.8"/><float name="roughness" value="0.5"/><ref name="clearcoat" id="grey"/><ref name="clearcoat_gloss" id="grey"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.0, 0.45, -0.5"/>
        <float name="radius" value="0.45"/>
        <bsdf type="principled"><rgb name="base_color" value="0.9, 0.6, 0.3"/><float name="metallic" value="0.8"/><float name="roughness" value="0.3"/><ref name="anisotropic" id="grey"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="1.2, 0.45, -0.5"/>
        <float name="radius" value="0.45"/>
        <bsdf type="principled"><rgb name="base_color" value="0.7, 0.2, 0.2"/><ref name="sheen" id="grey"/><ref name="sheen_tint" id="grey"/><float name="roughness" value="0.8"/><ref name="spec_tint" id="grey"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="-0.6, 0.45, 0.7"/>
        <float name="radius" value="0.45"/>
        <bsdf type="principled"><rgb name="base_color" value="0.9, 0.95, 1.0"/><ref name="spec_trans" id="grey"/><float name="roughness" value="0.15"/><float name="eta" value="1.45"/></bsdf>
    </shape>
    <shape type="sphere">
        <point name="center" value="0.6, 0.45, 0.7"/>
        <float name="radius" value="0.45"/>
        <bsdf type="principledthin"><rgb name="base_color" value="0.3, 0.8, 0.3"/><ref name="flatness" id="grey"/><ref name="sheen" id="grey"/><float name="diff_trans" value="0.6"/><float name="roughness" value="0.4"/></bsdf>
    </shape>
</scene>
