# The shadow-mapping exercise (lab 4.2): the faculty's logo (the letters FER, extruded) in a
# room lit by one spotlight. The room's floor and walls are solid slabs, so the depth pass
# (front faces culled, as in the lab) stores their far sides: a wrong lookup shows up as large
# misplaced shadows, not as "no shadow".
exercise: shadow-mapping
title: Shadow mapping of a logo under a spotlight
passes: [shadow_depth, main]
vertex_shader: scene.vert
outputs: [worldPos, worldNormal, uv, lightClipPos, viewPosLight]

objects:
  - name: floor
    mesh: {kind: box, lo: [-5.0, -0.3, -5.0], hi: [5.0, 0.0, 4.0], texel: 1.0}
    textures: {diffuseMap: {checker: [[0.78, 0.74, 0.66], [0.62, 0.58, 0.52]], cells: 2}}
  - name: back-wall
    mesh: {kind: box, lo: [-5.0, 0.0, -5.3], hi: [5.0, 5.0, -5.0], texel: 1.0}
    textures: {diffuseMap: {checker: [[0.82, 0.82, 0.80], [0.76, 0.76, 0.74]], cells: 4}}
  - name: left-wall
    mesh: {kind: box, lo: [-5.3, 0.0, -5.3], hi: [-5.0, 5.0, 4.0], texel: 1.0}
    textures: {diffuseMap: {checker: [[0.74, 0.80, 0.84], [0.70, 0.76, 0.80]], cells: 4}}
  - name: right-wall
    mesh: {kind: box, lo: [5.0, 0.0, -5.3], hi: [5.3, 5.0, 4.0], texel: 1.0}
    textures: {diffuseMap: {checker: [[0.74, 0.80, 0.84], [0.70, 0.76, 0.80]], cells: 4}}
  - name: logo
    mesh: {kind: logo, text: FER, cell: 0.24, depth: 0.45, origin: [-2.04, 0.0, -3.1]}
    textures: {diffuseMap: {checker: [[0.10, 0.33, 0.72], [0.12, 0.36, 0.76]], cells: 1}}

uniforms:
  lightColor: [1.0, 1.0, 1.0]
  kAmbient: 0.2
  kDiffuse: 0.9

# Feature isolation (see normal-mapping/scene.yaml). "ambient" is the student's own ambient term,
# which its shadowed pixels must equal: kDiffuse = 0 and a shadow map with nothing in it
# (`shadow_map: empty`), so that no point is shadowed whatever the student's test does.
variants:
  full: {}
  # the student's own light with nothing shadowed: shadows are measured against it, so a
  # gamma curve or constants of the student's own do not read as shadows. A test the wrong way
  # round shadows everything under an empty map and nothing under an occluded one: the
  # brighter of the two is the student's unshadowed light either way.
  lit: {shadow_map: empty}
  lit_occluded: {shadow_map: occluded}
  # ... and a test that compares depths in other units (scene units, clip z) lights every
  # point only under a map that stores more than any depth: the brightest of the three
  lit_far: {shadow_map: far}
  ambient: {kDiffuse: 0.0, shadow_map: empty}
  # no direct light anywhere, whatever constants the shader uses in place of kDiffuse: the
  # light far below the floor, aimed down (every surface faces away from it, every point is
  # outside its cone); what is left is the student's own ambient term
  unlit: {lightPos: [0.0, -1000.0, 0.0], lightDir: [0.0, -1.0, 0.0], shadow_map: empty}
  scaled: {kAmbient: 0.35, kDiffuse: 0.6, lightColor: [1.0, 0.8, 0.55]}
  # a flat shadow map at a depth inside the room's: every lookup, right or wrong, reads the
  # same value, so what the student's test shadows here is their depth's doing alone (a depth
  # compared larger than the map's shadows the surfaces in front of it: _sm.compares_deeper)
  probe: {shadow_map: probe}
  # the student's own ambient term under the tinted light of "scaled": shadowed points must
  # equal it there too (under a white light kAmbient * albedo * lightColor looks right)
  scaled_ambient: {kAmbient: 0.35, kDiffuse: 0.0, lightColor: [1.0, 0.8, 0.55], shadow_map: empty}
stress_variants: [full, lit, lit_occluded, lit_far, ambient, unlit]

light:
  cone_outer: 34.0             # half angle in degrees: spotCosOuter = cos(34°)
  cone_inner: 26.0
  x_max_depth: 25.0            # xMaxDepth: the depth pass stores viewPosLight.z / xMaxDepth
  near: 0.3
  frustum_margin: 1.12         # the light frustum's half angle, as a multiple of the cone's
  shadow_map_size: 1024

camera: {fov: 50.0, near: 0.1, far: 60.0}

poses:
  cameras:
    front: {eye: [0.0, 3.2, 7.0], target: [0.0, 1.0, -3.0]}
    side:  {eye: [-3.6, 2.8, 6.2], target: [0.4, 1.0, -3.2]}
    # close to the letters' feet, where a bias too large (above the lab's 0.005-0.02) lifts the
    # shadow off the floor: at the others' distance that strip is a few pixels wide
    contact: {eye: [1.6, 1.2, -2.0], target: [0.5, 0.2, -3.6]}
  lights:
    front-right: {pos: [2.4, 2.8, 2.2], target: [-0.8, 0.6, -4.2]}
    front-left:  {pos: [-2.8, 2.6, 1.8], target: [0.9, 0.6, -4.2]}
    high:        {pos: [0.5, 4.6, 0.8], target: [-0.2, 0.2, -4.0]}
    # aimed above the logo: its shadow falls in the cone's fringe (between the inner and the
    # outer angle), where no other light puts a shadow
    fringe:      {pos: [2.4, 2.8, 2.2], target: [1.0, 2.5, -4.2]}
  canonical:
    - [front, front-right]
    - [side, front-right]
    - [front, front-left]
    - [side, front-left]
    - [front, high]
    - [side, high]
    - [front, fringe]
    - [side, fringe]
    - [contact, high]
  stress:
    - name: light-grazing-floor
      camera: {eye: [0.0, 3.2, 7.0], target: [0.0, 1.0, -3.0]}
      light: {pos: [0.5, 0.9, 3.6], target: [0.0, 0.6, -5.0]}
      why: >-
        The light skims the floor: long shadows and n.l near 0 on the floor, where a bias that
        is too small shows acne and the depth slope is steepest.
    - name: light-close
      camera: {eye: [0.0, 3.2, 7.0], target: [0.0, 1.0, -3.0]}
      light: {pos: [0.4, 1.9, -1.6], target: [-0.2, 0.6, -4.0]}
      why: >-
        The light is right in front of the logo: a huge shadow, depths small compared with
        xMaxDepth (the 0.01 bias is 0.25 units, larger than some occluder distances here), and
        points behind the light (w < 0) that must stay unlit.
    - name: logo-half-outside-cone
      camera: {eye: [0.0, 3.2, 7.0], target: [0.0, 1.0, -3.0]}
      light: {pos: [4.2, 3.6, 2.5], target: [2.8, 0.0, -4.5]}
      why: >-
        Part of the logo is outside the cone: a lookup outside the light's frustum clamps to the
        shadow map's edge, and only the spotlight term keeps those points dark.
    - name: far-depths
      camera: {eye: [0.0, 3.2, 7.0], target: [0.0, 1.0, -3.0]}
      light: {pos: [1.5, 12.0, 13.5], target: [0.0, 0.6, -4.0]}
      why: >-
        The light is far away, so depths approach xMaxDepth (stored values near 1): the float
        precision of the comparison and a missing division by xMaxDepth matter most here.
