%YAML:1.0
---
format: aploop-camera-1
model: hyperbolic
image_width: 480
image_height: 480
a: 2.1000000000000001e-02
b: 1.7999999999999999e-02
scale: 1.4893617021276596e-04
cx: 2.3950000000000000e+02
cy: 2.3950000000000000e+02
inner_radius: 40.
outer_radius: 235.
