# Panels for flexmdo-panel-sizer size: the paper's materials (Table 2) with
# ASSUMED ply thickness and strengths (the paper gives neither):
#   ply 0.25 mm; X = Y = 600 MPa (tension and compression), S = 90 MPa for
#   the carbon fabric; foam strengths 1.0 MPa compression, 0.8 MPa shear.
# Load intensities of four panels of an aft-fuselage section (crown, side,
# keel) at 1 g and in gusts, tension positive.
materials:
  ply: {name: carbon fabric, e1_Pa: 45.0e9, e2_Pa: 45.0e9, g12_Pa: 4.0e9, nu12: 0.03,
        density_kg_per_m3: 1561, ply_thickness_m: 0.25e-3,
        xt_Pa: 600.0e6, xc_Pa: 600.0e6, yt_Pa: 600.0e6, yc_Pa: 600.0e6, s12_Pa: 90.0e6}
  core: {name: foam, e_Pa: 75.0e6, g_Pa: 24.0e6, density_kg_per_m3: 52,
         compressive_strength_Pa: 1.0e6, shear_strength_Pa: 0.8e6}
options:
  safety_factor: 1.5
  buckling_knockdown: 0.8
  max_plies_per_facing: 8
panels:
  - id: P1-crown
    width_m: 0.42
    frame_pitch_m: 3.5
    load_cases:
      - {name: 1g, nx_N_per_m: 40000, nxy_N_per_m: 2000}
      - {name: gust-up, nx_N_per_m: 95000, nxy_N_per_m: 6000}
      - {name: gust-down, nx_N_per_m: -25000, nxy_N_per_m: -6000}
  - id: P4-side
    width_m: 0.42
    frame_pitch_m: 3.5
    load_cases:
      - {name: 1g, nx_N_per_m: 2000, nxy_N_per_m: 18000}
      - {name: gust-up, nx_N_per_m: 5000, nxy_N_per_m: 42000}
      - {name: gust-down, nx_N_per_m: -2000, nxy_N_per_m: -15000}
  - id: P7-keel
    width_m: 0.42
    frame_pitch_m: 3.5
    load_cases:
      - {name: 1g, nx_N_per_m: -40000, nxy_N_per_m: 2000}
      - {name: gust-up, nx_N_per_m: -95000, nxy_N_per_m: 6000}
      - {name: gust-down, nx_N_per_m: 25000, nxy_N_per_m: -6000}
  - id: P7-keel-short-bay
    width_m: 0.42
    frame_pitch_m: 1.0
    load_cases:
      - {name: gust-up, nx_N_per_m: -95000, nxy_N_per_m: 6000}
  - id: P7-keel-stiffened
    concept: stiffened
    width_m: 0.42
    frame_pitch_m: 1.0
    load_cases:
      - {name: 1g, nx_N_per_m: -40000, nxy_N_per_m: 2000}
      - {name: gust-up, nx_N_per_m: -95000, nxy_N_per_m: 6000}
      - {name: gust-down, nx_N_per_m: 25000, nxy_N_per_m: -6000}
