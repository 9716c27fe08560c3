<?xml version="1.0"?>
<shape type="sphere" version="3.0.0">
    <point name="center" value="0, 1.6, 0.5"/>
    <float name="radius" value="0.2"/>
    <emitter type="area"><rgb name="radiance" value="$power"/></emitter>
</shape>
