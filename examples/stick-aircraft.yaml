# flexmdo case: the example twin-jet with its structure from a Nastran stick
# model (stick-aircraft.bdf beside this file, written for flexmdo): 3-D beam
# elements with physical axial and in-plane stiffness, CONM2 masses with
# offsets and full inertias, engines on pylons (RBE2), kinked wings. The
# beams are chains of its GRIDs and carry bizjet.yaml's strips; flight, gust
# and options are bizjet.yaml's. docs/loads.md, "Nastran aircraft".
#
#   build/bin/flexmdo-loads analyze examples/stick-aircraft.yaml --out DIR
#
# The closed loop runs on it as on bizjet.yaml (its materials, sections and
# study blocks below): the aft fuselage chain (GRIDs 1, 201 .. 210) is what
# the condensation's matrices replace, its elements keeping only E A
# (docs/orchestrator.md, "A Nastran aircraft"):
#
#   build/bin/flexmdo-orchestrator run examples/stick-aircraft.yaml --out DIR --in-process
aircraft:
  name: bizjet-stick
  description: the example twin-jet, structure from Nastran bulk data
  nastran_bulk_data: stick-aircraft.bdf
  reference_grid: 1
  beams:
    - name: fore_fuselage
      role: fore_fuselage
      grids: [1, 101, 102, 103, 104, 105, 106, 107, 108, 109, 110]
    - name: aft_fuselage
      role: aft_fuselage
      grids: [1, 201, 202, 203, 204, 205, 206, 207, 208, 209, 210]
    - name: right_wing
      role: right_wing
      incidence_deg: 2
      grids: [300, 301, 302, 303, 304, 305, 306, 307, 308, 309, 310]
      strips:
        strip_count: 10
        to_m: 7.15
        chord_m: [2.7, 1.3]
        lift_slope_per_rad: 5.0
        cl0: 0.15
        cm0: -0.05
        cd0: 0.03
        ref_axis_chord_fraction: 0.4
        control_effectiveness: 0.5
        control_from_m: 4.5
    - name: left_wing
      role: left_wing
      incidence_deg: 2
      grids: [400, 401, 402, 403, 404, 405, 406, 407, 408, 409, 410]
      strips:
        strip_count: 10
        to_m: 7.15
        chord_m: [2.7, 1.3]
        lift_slope_per_rad: 5.0
        cl0: 0.15
        cm0: -0.05
        cd0: 0.03
        ref_axis_chord_fraction: 0.4
        control_effectiveness: 0.5
        control_from_m: 4.5
    - name: right_horizontal_tail
      role: right_horizontal_tail
      incidence_deg: -2
      downwash_gradient: 0.35
      grids: [500, 501, 502, 503, 504, 505]
      strips:
        strip_count: 5
        to_m: 2.6
        chord_m: [1.4, 0.75]
        lift_slope_per_rad: 4.0
        cd0: 0.01
        ref_axis_chord_fraction: 0.4
        control_effectiveness: 0.5
    - name: left_horizontal_tail
      role: left_horizontal_tail
      incidence_deg: -2
      downwash_gradient: 0.35
      grids: [600, 601, 602, 603, 604, 605]
      strips:
        strip_count: 5
        to_m: 2.6
        chord_m: [1.4, 0.75]
        lift_slope_per_rad: 4.0
        cd0: 0.01
        ref_axis_chord_fraction: 0.4
        control_effectiveness: 0.5
    - name: vertical_tail
      role: vertical_tail
      grids: [700, 701, 702, 703, 704, 705]
      strips:
        strip_count: 5
        to_m: 2.5
        chord_m: [2.2, 1.1]
        lift_slope_per_rad: 3.5
        cd0: 0.01
        ref_axis_chord_fraction: 0.4
        control_effectiveness: 0.5

monitoring_stations:
  - {name: aft_fuselage_engines, beam: aft_fuselage, station_m: 3.55, axes: body}
  - {name: wing_mid_right, beam: right_wing, station_m: 3.575}

flight:
  true_airspeed_m_per_s: 160
  altitude_m: 4000
  thrust_line_z_m: 0.5

gust:
  gradients_m: [9, 20, 35, 50, 65, 80, 95, 107]
  up_and_down: true
  max_landing_mass_kg: 6370
  max_takeoff_mass_kg: 6700
  max_zero_fuel_mass_kg: 5000
  max_operating_altitude_m: 13100

# Aerodynamics: strips (the paper's method, the default) or a vortex lattice
# over every surface together, laid on the strips' planform (4 chordwise
# panels per strip, carry-through across the fuselage): method: vortex_lattice.
# unsteady: true lets the strips' lift lag (Wagner, Kussner; docs/loads.md).
aerodynamics:
  method: strip

# Monitoring stations: named cuts reported with histories, envelope and
# correlated loads (loads.json "monitoring_stations", monitoring_histories.csv),
# in the beam's own axes or, with axes: body, in body axes.
loads_options:
  time_span_s: 10
  output_rate_hz: 200
  structural_damping_ratio: 0.02
  cvode_relative_tolerance: 1.0e-6
  cvode_absolute_tolerance: 1.0e-9
  control_law: lqr
  lqr_state_weight: 1.0
  lqr_control_weight: 10.0
  # 30 modes (up to 120 Hz here); left out, every mode up to
  # mode_cutoff_frequency_hz (default 50 Hz) is kept.
  elastic_mode_count: 30
  fixed_control_loads: false      # true: every gust also with the controls held at trim

# Materials of the aft fuselage panels: the paper's Table 2 moduli and
# densities, with ASSUMED ply thickness and strengths (the paper gives none):
# ply 0.25 mm, X = Y = 600 MPa, S = 90 MPa; foam 1.0 MPa compression, 0.8 MPa shear.
materials:
  ply: {name: carbon fabric, e1_Pa: 45.0e9, e2_Pa: 45.0e9, g12_Pa: 4.0e9, nu12: 0.03,
        density_kg_per_m3: 1561, ply_thickness_m: 0.25e-3,
        xt_Pa: 600.0e6, xc_Pa: 600.0e6, yt_Pa: 600.0e6, yc_Pa: 600.0e6, s12_Pa: 90.0e6}
  core: {name: foam, e_Pa: 75.0e6, g_Pa: 24.0e6, density_kg_per_m3: 52,
         compressive_strength_Pa: 1.0e6, shear_strength_Pa: 0.8e6}

# Section sizing (flexmdo-section-sizer, docs/section.md). ASSUMED outline: a
# 1.6 m cabin section for the first 2 m of the aft fuselage, tapering to
# 0.7 m at the tail cone (the deck's aft CBAR properties fall as radius^3).
sections:
  outline:
    panel_count: 12
    station_m: [0, 2.0, 7.1]
    half_width_m: [0.80, 0.80, 0.35]
    half_height_m: [0.80, 0.80, 0.35]
  min_frame_pitch_m: 0.1
  safety_factor: 1.5
  frame: {model: shanley}
  concepts:
    - {concept: sandwich}                        # Lmax: the length left (the paper)
    - {concept: stiffened, max_frame_pitch_m: 2.0}

# The closed loop (flexmdo-orchestrator, docs/orchestrator.md). ASSUMED:
# 100 kg of the CONM2 masses on the aft GRIDs 201 .. 210 are its structure
# (skins and frames); the condensed structure of each design replaces it,
# the rest (systems, furnishing) stays. The engines hang on their own GRIDs
# (RBE2 pylons) and stay as the deck has them.
#
# The sandwich concept converges in 3 iterations. The stiffened one (add it
# to concepts) does not within 6 here: its designs of equal mass and layout
# differ in stiffness by 4 to 23 %, and the aft root's axial force, a
# dynamic load in the deck (engines and tails rocking fore and aft on the
# bending aft fuselage; the case-file beams are rigid axially), moves 3 to
# 19 % with them (docs/orchestrator.md, "A Nastran aircraft").
study:
  concepts: [sandwich]
  max_iterations: 6
  mass_tolerance: 0.01
  root_load_tolerance: 0.02
  layout_tolerance_m: 0.02
  layout_keep_tolerance: 0.02     # keep last iteration's pitch if at most 2 % heavier per length
  layout_search_tolerance: 0.02   # loads moved less than 2 % along the aft fuselage: keep the layout, no pitch search
  loads_reuse_tolerance: 0.005
  structural_mass_in_beam_kg: 100
