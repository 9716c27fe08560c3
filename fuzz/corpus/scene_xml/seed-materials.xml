<?xml version="1.0"?>
<!-- Included by include.xml: materials, and a further include found from the scene's
     folder (not from this one), as Mitsuba resolves it. -->
<scene version="3.0.0">
    <bsdf type="diffuse" id="wall"><rgb name="reflectance" value="$wall"/></bsdf>
    <include filename="parts/light.xml"/>
</scene>
