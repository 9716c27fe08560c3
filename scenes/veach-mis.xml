<?xml version="1.0"?>
<!-- Veach's test scene for multiple importance sampling (Veach & Guibas 1995), the built-in
     scene scenes/veach-mis.toml written as Mitsuba 3 XML: four GGX plates, from nearly a mirror
     (the farthest) to quite rough (the nearest), reflect four sphere lights of radius 0.03 to
     0.9 and radiance 0.4 / r^2 (the same power each); a diffuse floor and back wall.

       mitsuba scenes/veach-mis.xml -D spp=256
       mcrt render scenes/veach-mis.xml -i direct:strategy=light

     Differences from the TOML scene: Mitsuba's direct integrator weighs its two strategies by
     the power heuristic (the TOML asks for the balance heuristic), and the XML cannot ask mcrt
     to sample the spheres by solid angle (the TOML's sampling = "solid_angle"): mcrt samples
     their area, Mitsuba the cone they subtend. Both change the noise only. The spheres get a
     grey diffuse BSDF of reflectance 0.5, the BSDF mcrt gives a TOML shape without a material
     (Mitsuba would give an emitter without a BSDF a black one). -->
<scene version="3.0.0">
    <default name="spp" value="64"/>

    <!-- one emitter sample and one BSDF sample per pixel sample -->
    <integrator type="direct">
        <integer name="emitter_samples" value="1"/>
        <integer name="bsdf_samples" value="1"/>
    </integrator>

    <sensor type="perspective">
        <float name="fov" value="28"/>
        <string name="fov_axis" value="smaller"/>
        <transform name="to_world">
            <lookat origin="0, 2, 15" target="0, -1.9, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="independent">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="384"/>
            <integer name="height" value="256"/>
            <rfilter type="box"/>
        </film>
    </sensor>

    <bsdf type="roughconductor" id="plate-1">
        <string name="material" value="none"/>
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.005"/>
    </bsdf>
    <bsdf type="roughconductor" id="plate-2">
        <string name="material" value="none"/>
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.02"/>
    </bsdf>
    <bsdf type="roughconductor" id="plate-3">
        <string name="material" value="none"/>
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.05"/>
    </bsdf>
    <bsdf type="roughconductor" id="plate-4">
        <string name="material" value="none"/>
        <string name="distribution" value="ggx"/>
        <float name="alpha" value="0.1"/>
    </bsdf>
    <bsdf type="diffuse" id="wall">
        <rgb name="reflectance" value="0.4"/>
    </bsdf>
    <bsdf type="diffuse" id="light-surface">
        <rgb name="reflectance" value="0.5"/>
    </bsdf>

    <!-- The plates, from the top (farthest) to the bottom (nearest), each a 9 x 0.9 rectangle
         tilted about x; each 0.55 lower and 0.9 nearer than the one before. -->
    <shape type="rectangle" id="plate-1-shape">
        <transform name="to_world">
            <scale x="4.5" y="0.45" z="1"/>
            <rotate x="1" angle="-43.26"/>
            <translate x="0" y="-1.9" z="-0.6"/>
        </transform>
        <ref id="plate-1"/>
    </shape>
    <shape type="rectangle" id="plate-2-shape">
        <transform name="to_world">
            <scale x="4.5" y="0.45" z="1"/>
            <rotate x="1" angle="-56.91"/>
            <translate x="0" y="-2.45" z="0.3"/>
        </transform>
        <ref id="plate-2"/>
    </shape>
    <shape type="rectangle" id="plate-3-shape">
        <transform name="to_world">
            <scale x="4.5" y="0.45" z="1"/>
            <rotate x="1" angle="-65.86"/>
            <translate x="0" y="-3" z="1.2"/>
        </transform>
        <ref id="plate-3"/>
    </shape>
    <shape type="rectangle" id="plate-4-shape">
        <transform name="to_world">
            <scale x="4.5" y="0.45" z="1"/>
            <rotate x="1" angle="-71.94"/>
            <translate x="0" y="-3.55" z="2.1"/>
        </transform>
        <ref id="plate-4"/>
    </shape>

    <!-- the floor, below the lowest plate: z from -3 to 9 -->
    <shape type="rectangle" id="floor">
        <transform name="to_world">
            <scale x="12" y="6" z="1"/>
            <rotate x="1" angle="-90"/>
            <translate x="0" y="-4.2" z="3"/>
        </transform>
        <ref id="wall"/>
    </shape>
    <!-- the back wall, 3 behind the lights: y from -4.2 to 9.8 -->
    <shape type="rectangle" id="back">
        <transform name="to_world">
            <scale x="12" y="7" z="1"/>
            <translate x="0" y="2.8" z="-3"/>
        </transform>
        <ref id="wall"/>
    </shape>

    <!-- the lights in a row above the plates -->
    <shape type="sphere" id="light-r0.03">
        <point name="center" value="-3.75, 0, 0"/>
        <float name="radius" value="0.03"/>
        <ref id="light-surface"/>
        <emitter type="area"><rgb name="radiance" value="444.44"/></emitter>
    </shape>
    <shape type="sphere" id="light-r0.1">
        <point name="center" value="-1.25, 0, 0"/>
        <float name="radius" value="0.1"/>
        <ref id="light-surface"/>
        <emitter type="area"><rgb name="radiance" value="40"/></emitter>
    </shape>
    <shape type="sphere" id="light-r0.3">
        <point name="center" value="1.25, 0, 0"/>
        <float name="radius" value="0.3"/>
        <ref id="light-surface"/>
        <emitter type="area"><rgb name="radiance" value="4.4444"/></emitter>
    </shape>
    <shape type="sphere" id="light-r0.9">
        <point name="center" value="3.75, 0, 0"/>
        <float name="radius" value="0.9"/>
        <ref id="light-surface"/>
        <emitter type="area"><rgb name="radiance" value="0.49383"/></emitter>
    </shape>
</scene>
