# The section of the Domus museum hall (A Coruna) where Gamallo, Quintia, Regueiro and
# Mucientes localize their guide robot from the ceiling lights (seed 003). The 30 lights of
# Table I ("Position in metres of the beacons") are the light_table elements below, copied
# digit for digit; the localizer's beacon map is built from them (pipelines/world_maps.h), and
# tests hold both to the paper's table. Everything else (hall outline, ceiling structure, clutter) is
# chosen around them (docs/scenes.md).
#
# World frame: the frame of Table I and Fig. 3(a), metres, z up from the floor (the camera
# sits 1.8 m above the floor, Sec. I).
#   - type E and A glares hang 10.5 to 11.6 m up under the hall's high ceiling (z = 11.80);
#   - type B glares sit 3.14 to 3.29 m up under a low ceiling (a mezzanine, z = 3.35) that
#     covers x 13.5..30.5, y -1.8..6.0.
name: museum_domus
description: Domus museum hall section with the ceiling lights of Gamallo et al. Table I

palette:
  museum_floor: [0.55, 0.50, 0.45]
  museum_wall: [0.80, 0.78, 0.74]
  ceiling_dark: [0.18, 0.18, 0.20]
  beam: [0.10, 0.10, 0.11]
  panel: [0.85, 0.85, 0.82]
  vent: [0.25, 0.25, 0.27]
  window: [0.80, 0.85, 0.90]
  wood: [0.45, 0.30, 0.18]
  stone: [0.60, 0.58, 0.55]

illumination:
  ambient: 0.30
  directional:
    - {direction: [0.2, 0.6, -0.7], intensity: 0.35}
  # Daylight through the south window band (drawn only when a run asks: render: {daylight:
  # true}, omnisim render --daylight; docs/scenes.md, "Daylight and reflections"). The emission
  # is the daylight's near-IR radiance relative to the lamps' (emission 8), all chosen, none
  # measured in the Domus:
  #   sky seen through the window: 2700 cd/m2, the CIE standard overcast sky (Moon and Spencer's
  #     gradation, L = Lz (1 + 2 sin h) / 3, Lz = 9 Eh / (7 pi)) under Eh = 10 klx of horizontal
  #     daylight, at the band's elevation from the floor (h = 30 deg);
  #   a lamp's glare face: 12 600 cd/m2, a 300 W tungsten-halogen lamp (about 5000 lm, 17 lm/W)
  #     spread evenly over the 0.2 m disc (L = flux / (pi area));
  #   near-IR per unit luminance, silicon behind an IR-pass filter (720 to 1100 nm): a 3000 K
  #     lamp gives 4.27 times what 6500 K daylight gives (Planck's law against the CIE V curve);
  #   clear float glass passes 0.8 of the near IR (Rubin 1985, Solar Energy Materials 12).
  # 8 x (2700 x 0.8 / 12 600) / 4.27 = 0.32 of a lamp's white, 0.36 of the window's paler
  # colour (luminance 0.95 against 0.84): under an overcast sky the window is a grey band in the
  # IR image (a quarter of saturation), not a saturated one; a sunlit facade or a clear sky
  # near the sun would be about ten times brighter.
  daylight: {windows: [window], emission: 0.36}
# The window's glass mirrors the lamps (render: {reflections: true}): clear float glass, n =
# 1.52 (Rubin 1985), two faces: 4.3 % a face at normal incidence, 8.2 % the pane (the Fresnel
# reflectance at normal incidence; more at grazing, not modelled).
reflections:
  - {object: window, refractive_index: 1.52, faces: 2}

objects:
  # --- Floor, walls, ceilings --------------------------------------------------------------
  # Hall: x -9.0..30.5, y -13.5..6.0, walls up to the high ceiling.
  - box: {name: floor, position: [10.75, -3.75, -0.05], size: [39.5, 19.5, 0.1], colour: museum_floor, variation: 0.08}
  - box: {name: wall, position: [-9.1, -3.75, 5.9], size: [0.2, 19.9, 11.8], colour: museum_wall}
  - box: {name: wall, position: [30.6, -3.75, 5.9], size: [0.2, 19.9, 11.8], colour: museum_wall}
  - box: {name: wall, position: [10.75, -13.6, 5.9], size: [39.9, 0.2, 11.8], colour: museum_wall}
  - box: {name: wall, position: [10.75, 6.1, 5.9], size: [39.9, 0.2, 11.8], colour: museum_wall}
  # High ceiling: underside at z = 11.80, just above the highest glare (E6, 11.60).
  - box: {name: ceiling, position: [10.75, -3.75, 11.9], size: [39.9, 19.9, 0.2], colour: ceiling_dark}
  # Low ceiling (mezzanine): underside at z = 3.35, just above the highest type B glare (B13, 3.29).
  - box: {name: ceiling, position: [22.0, 2.1, 3.5], size: [17.0, 7.8, 0.3], colour: ceiling_dark}
  # Columns under the mezzanine's open edge.
  - cylinder: {name: column, position: [13.8, -1.5, 1.675], radius: 0.25, height: 3.35, colour: stone}
  - cylinder: {name: column, position: [19.5, -1.5, 1.675], radius: 0.25, height: 3.35, colour: stone}
  - cylinder: {name: column, position: [26.0, -1.5, 1.675], radius: 0.25, height: 3.35, colour: stone}

  # --- Dark ceiling structure: beams 0.3 m wide, 0.2 m deep, under the high ceiling ---------
  - box: {name: ceiling_beam, position: [-8.0, -3.75, 11.7], size: [0.3, 19.5, 0.2], colour: beam}
  - box: {name: ceiling_beam, position: [-1.0, -3.75, 11.7], size: [0.3, 19.5, 0.2], colour: beam}
  - box: {name: ceiling_beam, position: [3.6, -3.75, 11.7], size: [0.3, 19.5, 0.2], colour: beam}
  - box: {name: ceiling_beam, position: [8.2, -3.75, 11.7], size: [0.3, 19.5, 0.2], colour: beam}
  - box: {name: ceiling_beam, position: [13.2, -3.75, 11.7], size: [0.3, 19.5, 0.2], colour: beam}
  - box: {name: ceiling_beam, position: [18.4, -3.75, 11.7], size: [0.3, 19.5, 0.2], colour: beam}
  - box: {name: ceiling_beam, position: [24.0, -3.75, 11.7], size: [0.3, 19.5, 0.2], colour: beam}
  - box: {name: ceiling_beam, position: [29.0, -3.75, 11.7], size: [0.3, 19.5, 0.2], colour: beam}
  - box: {name: ceiling_beam, position: [10.75, -6.5, 11.7], size: [39.5, 0.3, 0.2], colour: beam}
  - box: {name: ceiling_beam, position: [10.75, 1.5, 11.7], size: [39.5, 0.3, 0.2], colour: beam}

  # --- Clutter a light detector must reject: bright but not emissive --------------------------
  # Pale panels on the high ceiling, between the glares.
  - box: {name: ceiling_panel, position: [-5.0, -7.8, 11.79], size: [1.5, 0.8, 0.02], colour: panel}
  - box: {name: ceiling_panel, position: [2.2, -4.5, 11.79], size: [1.5, 0.8, 0.02], colour: panel}
  - box: {name: ceiling_panel, position: [6.5, -8.5, 11.79], size: [1.5, 0.8, 0.02], colour: panel}
  - box: {name: ceiling_panel, position: [17.0, -7.8, 11.79], size: [1.5, 0.8, 0.02], colour: panel}
  - box: {name: ceiling_panel, position: [26.5, -9.0, 11.79], size: [1.5, 0.8, 0.02], colour: panel}
  # Acoustic panels on the low ceiling, between the type B glares.
  - box: {name: ceiling_panel, position: [16.5, 0.5, 3.345], size: [0.6, 0.6, 0.01], colour: panel}
  - box: {name: ceiling_panel, position: [19.0, 1.0, 3.345], size: [0.6, 0.6, 0.01], colour: panel}
  - box: {name: ceiling_panel, position: [20.5, -0.8, 3.345], size: [0.6, 0.6, 0.01], colour: panel}
  - box: {name: ceiling_panel, position: [23.3, 1.2, 3.345], size: [0.6, 0.6, 0.01], colour: panel}
  - box: {name: ceiling_panel, position: [26.0, 3.5, 3.345], size: [0.6, 0.6, 0.01], colour: panel}
  - box: {name: ceiling_panel, position: [29.0, 0.5, 3.345], size: [0.6, 0.6, 0.01], colour: panel}
  # Round air vents (discs facing down).
  - disc: {name: vent, position: [18.5, -0.5, 3.348], rpy_deg: [180, 0, 0], radius: 0.2, colour: vent}
  - disc: {name: vent, position: [25.8, 1.0, 3.348], rpy_deg: [180, 0, 0], radius: 0.2, colour: vent}
  - disc: {name: vent, position: [16.0, 4.5, 3.348], rpy_deg: [180, 0, 0], radius: 0.2, colour: vent}
  - disc: {name: vent, position: [0.0, -12.5, 11.795], rpy_deg: [180, 0, 0], radius: 0.3, colour: vent}
  - disc: {name: vent, position: [12.0, -12.5, 11.795], rpy_deg: [180, 0, 0], radius: 0.3, colour: vent}
  # A high window band on the south wall.
  - box: {name: window, position: [10.0, -13.49, 7.0], size: [30.0, 0.02, 2.0], colour: window}
  # Exhibits on the floor, near the walls.
  - box: {name: exhibit, position: [-6.5, 3.5, 0.6], size: [1.0, 2.0, 1.2], colour: wood}
  - cylinder: {name: exhibit, position: [5.0, 4.0, 1.0], radius: 0.4, height: 2.0, colour: stone}
  - box: {name: exhibit, position: [10.0, -12.5, 0.75], size: [3.0, 1.0, 1.5], colour: wood}
  - box: {name: exhibit, position: [28.8, -5.0, 0.5], size: [1.5, 1.5, 1.0], colour: wood}

  # --- The glares of Table I ------------------------------------------------------------------
  # Each is an emitting disc facing down at exactly the table's (x, y, z), a dark housing just
  # above it and a stem up to its ceiling (all housings and stems: object light_fixture).
  # Type E: large glares hanging from the high ceiling.
  - light_table:
      radius: 0.20
      emission: 8
      housing: {radius: 0.24, height: 0.08}
      stem_to: 11.80
      positions:
        E1: [-3.45, -2.26, 11.39]
        E2: [1.34, -2.15, 11.24]
        E3: [5.9, -2.04, 11.29]
        E4: [10.56, -2.25, 11.43]
        E5: [15.8, -2.50, 11.48]
        E6: [21.1, -2.80, 11.60]
  # Type A: large glares, most on a lower level of the high ceiling.
  - light_table:
      radius: 0.20
      emission: 8
      housing: {radius: 0.24, height: 0.08}
      stem_to: 11.80
      positions:
        A1: [-6.45, -10.00, 11.39]
        A2: [0.34, -9.15, 10.50]
        A3: [5.9, -10.24, 10.50]
        A4: [10.56, -11.25, 10.50]
        A5: [15.8, -10.50, 10.50]
        A6: [21.1, -5.70, 10.50]
  # Type B: small glares under the low ceiling. (Table I's last row reads "R65" in our copy of
  # the paper: B65, the fifth of the B6x row.)
  - light_table:
      radius: 0.10
      emission: 6
      housing: {radius: 0.12, height: 0.04}
      stem_to: 3.35
      positions:
        B11: [14.98, 2.86, 3.25]
        B12: [14.98, 2.00, 3.25]
        B13: [14.99, 1.69, 3.29]
        B21: [17.71, 3.51, 3.24]
        B22: [17.5, 2.28, 3.24]
        B31: [20.16, 3.21, 3.16]
        B41: [22.13, 3.08, 3.16]
        B42: [22.13, 2.08, 3.16]
        B43: [22.13, 0.3, 3.16]
        B51: [24.34, 2.47, 3.14]
        B52: [24.34, 2.07, 3.14]
        B53: [24.54, 1.77, 3.14]
        B54: [24.34, -0.97, 3.24]
        B61: [27.50, 1.97, 3.24]
        B62: [27.50, 1.67, 3.24]
        B63: [27.50, 1.37, 3.24]
        B64: [27.50, 0.17, 3.24]
        B65: [27.50, -1.27, 3.24]
