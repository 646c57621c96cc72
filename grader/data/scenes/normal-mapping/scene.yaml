# The normal-mapping exercise (lab 4.1): a brick cube under one point light.
# Poses: canonical ones are graded and shown; stress ones probe numerical corner cases and each
# says why it is extreme and which student code it breaks.
exercise: normal-mapping
title: Normal mapping on a textured cube
passes: [main]                 # no depth pass in this scene
vertex_shader: scene.vert
outputs: [worldPos, worldNormal, worldTangent, worldBitangent, uv, lightDirTS, viewDirTS]

objects:
  - name: cube
    mesh: {kind: cube, size: 2.0}
    rotation: [0, 0, 0]
    textures: {diffuseMap: assets/diffuse.png, normalMap: assets/normal.png}

uniforms:                      # every uniform of SPEC §2; poses may override
  lightColor: [1.0, 1.0, 1.0]
  kAmbient: 0.15
  kDiffuse: 0.75
  kSpecular: 0.7
  shininess: 16.0

# Feature isolation: the grader owns every uniform, so each check compares renders with one term
# switched off or rescaled. Each variant is rendered at every canonical pose for the student, the
# references, the template and the known mistakes; stress poses use stress_variants.
variants:
  full: {}
  diffuse: {kSpecular: 0.0}
  ambient: {kDiffuse: 0.0, kSpecular: 0.0}
  specular: {kAmbient: 0.0, kDiffuse: 0.0}
  scaled: {kAmbient: 0.3, kDiffuse: 0.45, kSpecular: 0.0, lightColor: [1.0, 0.75, 0.5]}
  specular2: {kAmbient: 0.0, kDiffuse: 0.0, kSpecular: 0.35, shininess: 48.0, lightColor: [0.35, 0.75, 1.0]}
  # "specular" with one uniform changed: a render that stays the same does not use it (the
  # specular check's responses; whatever else the shader does, it is the same in both)
  specular_half: {kAmbient: 0.0, kDiffuse: 0.0, kSpecular: 0.35}
  specular_sharp: {kAmbient: 0.0, kDiffuse: 0.0, shininess: 48.0}
stress_variants: [full, specular]

# Correct code that renders differently from the references. Each reading is every reference
# rendered again with one change, and the checks whose measure it changes (specular,
# specular_view_dependent, image_match) accept it where no reference passes:
# - edit: the reference files' lines marked `// reading <name>: <code>` hold <code> instead;
# - filter: nearest reads the texture files without filtering, as texelFetch does.
# Any other lookup (texture, textureLod(.., 0), textureGrad) reads the same texels: the
# textures are uploaded from the level the canonical views need (render.base_level).
readings:
  raw-normal:
    title: the decoded normal not re-normalised   # the handout asks only to scale it (4.1)
    note: >-
      Your decoded normal is not re-normalised. The handout asks only to scale it to [-1, 1],
      so it was graded that way; normalize() after decoding makes the highlight exact where
      the texture is filtered.
    edit: true
  unfiltered:
    title: texels read without filtering (texelFetch)
    note: >-
      Your shader reads the textures without filtering (texelFetch or a nearest lookup), which
      was accepted; texture() gives smoother shading.
    filter: nearest

camera: {fov: 38.0, near: 0.1, far: 50.0, target: [0.0, 0.0, 0.0]}

poses:
  # Chosen by rendering the reference's specular term alone: in every canonical pose the
  # highlight covers a clear part of a visible face, and it moves between the cameras of a light;
  # the highlights fall on the +z, -x, +x and +y faces (four different tangent frames). The
  # cameras above show the top face, which the others see edge-on: under "top" with its
  # highlight, under "top-grazing" lit from -x so that its relief shows a wrong tangent there
  # (a mistake confined to one face must show somewhere: tests/test_stress_claims.py).
  cameras:
    left:        [-1.46, 1.12, 5.08]
    far-left:    [-3.93, 1.12, 3.53]
    right:       [1.46, 1.12, 5.08]
    side-left:   [-5.2, 1.12, 0.92]
    front-right: [2.8, 1.12, 4.48]
    east:        [5.08, 1.12, 1.46]
    north-east:  [3.53, 1.12, 3.93]
    above:       [1.6, 4.8, 3.2]
    above-left:  [-1.4, 4.8, 3.2]
  lights:
    key:  [2.17, 1.16, 3.76]
    side: [-3.76, 1.16, 2.17]
    back-right: [3.76, 1.16, -2.17]   # puts the highlight on the +x face (a non-identity frame)
    top: [-0.3, 4.8, -3.4]            # the top (+y) face's highlight, seen from above
    top-grazing: [-4.5, 2.2, 0.5]     # the top face's relief under a low light from -x (T on top is +x)
  canonical:
    - [left, key]
    - [far-left, key]
    - [right, key]
    - [front-right, key]
    - [side-left, side]
    - [front-right, side]
    - [left, side]
    - [right, side]
    - [east, back-right]
    - [north-east, back-right]
    - [above, top]
    - [above-left, top]
    - [above, top-grazing]
  stress:
    - name: light-grazing
      camera: [3.2, 2.3, 3.6]
      light: [6.0, 1.02, 0.0]
      why: >-
        The light lies almost in the plane of the top face: n.l is about 0 there, so an ungated
        Phong term and the sign of dot products decide what shows; pow(dot(r,v), m) without max()
        gives NaN on the faces the light cannot see.
    - name: light-behind
      camera: [3.2, 2.3, 3.6]
      light: [-3.0, -3.5, -4.0]
      why: >-
        The light is behind all three visible faces: only ambient should remain. An ungated
        Phong highlight may appear (accepted, see GRADING-NOTES); a negative base in pow gives NaN.
    - name: camera-grazing
      camera: [5.5, 1.4, 0.3]
      light: [3.0, 3.5, 4.0]
      why: >-
        The camera looks along the top face: v is nearly perpendicular to n, so r.v and n.h are
        small and unnormalized view vectors show up; the +x face is seen head-on.
    - name: light-equals-view
      camera: [3.2, 2.3, 3.6]
      light: [-3.2, -2.3, -3.6]
      why: >-
        Light and eye on opposite sides of the cube: where the line between them crosses the
        visible faces, l = -v and the half vector v + l is zero, so normalize(v + l) is 0/0 = NaN
        there unless the code guards it; elsewhere the light is behind every visible face.
    - name: shininess-2
      camera: [3.2, 2.3, 3.6]
      light: [3.0, 3.5, 4.0]
      uniforms: {shininess: 2.0}
      why: >-
        A very broad highlight: specular covers whole faces, code that clamps badly or adds the
        highlight where n.l < 0 shows it.
    - name: shininess-512
      camera: [3.2, 2.3, 3.6]
      light: [3.0, 3.5, 4.0]
      uniforms: {shininess: 512.0}
      why: >-
        A tiny, very bright highlight: pow with a large exponent underflows to 0 and overflows to
        Inf for bases > 1 (an unnormalized vector).
