# The advanced task (lab 4.1): a wall made from a stretched cube, textured with the student's
# own photo and the normal map made from it, rendered with and without the normal map:
#   shader-grader render FILE --exercise normal-mapping --scene wall --diffuse PHOTO --normal NORMAL
# Not graded: only what a picture needs (no variants, no readings, no stress poses).
exercise: normal-mapping
title: A wall with a photo texture and its normal map
passes: [main]
vertex_shader: scene.vert
outputs: [worldPos, worldNormal, worldTangent, worldBitangent, uv, lightDirTS, viewDirTS]

objects:
  - name: wall
    # 5 x 2.5 x 0.2 units; uv in units of 2.5, so the photo spans the wall's height, twice across
    mesh: {kind: box, lo: [-2.5, -1.25, -0.1], hi: [2.5, 1.25, 0.1], texel: 2.5}
    textures: {diffuseMap: assets/diffuse.png, normalMap: assets/normal.png}

uniforms:
  lightColor: [1.0, 1.0, 1.0]
  kAmbient: 0.15
  kDiffuse: 0.8
  kSpecular: 0.35
  shininess: 24.0

variants:
  full: {}

camera: {fov: 45.0, near: 0.1, far: 50.0, target: [0.0, 0.0, 0.0]}

poses:
  cameras:
    front: [0.0, 0.0, 7.2]
    oblique: [-4.0, 0.6, 5.8]
  lights:
    # low from the left: the relief's shadows show most under a grazing light
    grazing-left: [-4.5, 0.4, 1.2]
    above-right: [2.5, 3.5, 3.0]
  canonical:
    - [front, grazing-left]
    - [front, above-right]
    - [oblique, grazing-left]
