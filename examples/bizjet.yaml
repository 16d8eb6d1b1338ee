# flexmdo case: an executive twin-jet like the one of Baluch and van Tooren
# (aft fuselage about 7.1 m), built from public data of a Citation II-class
# aircraft (Cessna Ce550). Units are SI and in every key's name.
#
# Public data used (TU Delft Citation II flight-dynamics data sets, type data):
#   wing area 30.0 m2, span 15.911 m, mean chord 2.0569 m, CL_alpha 5.084 /rad,
#   horizontal tail area 0.2 S = 6 m2, span 5.791 m, incidence -2 deg,
#   MTOW about 6700 kg, basic empty mass 4161 kg, length about 14.4 m,
#   engines (two JT15D turbofans) on the aft fuselage.
#
# ASSUMPTIONS (not published; chosen with the reasoning given):
#   - Axes: O_f at the wing/fuselage junction, x aft, y starboard, z up.
#     Fore fuselage 6.5 m ahead of O_f, aft fuselage 7.1 m behind (the paper's).
#   - Analysis mass about 6000 kg (a mid-weight gust case below MTOW):
#     fore fuselage 2200 kg (cockpit, forward cabin, crew, avionics, payload),
#     aft fuselage 1100 kg + 2 x 300 kg engines with nacelles and pylons,
#     each wing 950 kg (structure about 350 kg + fuel 600 kg), horizontal tail
#     2 x 45 kg, vertical tail 70 kg.
#   - Stiffness: fuselage a stiffened aluminium tube of radius 0.8 m (EI about
#     2e8 N m2 at the wing, falling as radius^3 towards the tail cone and the
#     nose); wing box EI 2.6e7 N m2 at the root to 1.8e6 at the tip, GJ about half.
#     These put the first wing bending and the first fuselage bending in the
#     usual ranges for this class (printed by flexmdo-loads analyze).
#   - Aerodynamics: strip lift slopes 5.0 /rad (wing), 4.0 (tails, lower aspect
#     ratio), zero-lift drag carried by the wing strips (aircraft CD0 about 0.04
#     with the fuselage), elastic axis at 40 % chord, c.g. at 45 % chord.
#     Elevator, aileron and rudder effectiveness 0.5 (d alpha / d delta).
#     Downwash gradient at the tail 0.35 (d epsilon / d alpha of the wing's
#     lift, rigid, elastic and gust, convected to the tail: docs/loads.md).
#   - Flight condition: V_C-like cruise at 4000 m, 160 m/s TAS (131 m/s EAS).
#   - Gust: CS-25.341 with the flight-profile alleviation factor from
#     MLW 6370 kg, MTOW 6700 kg, MZFW 5000 kg, Zmo 13100 m; the CS-25 range of
#     gradients, up and down.
aircraft:
  name: bizjet
  description: Citation II-class executive twin-jet (assumed structure, see header)
  beams:
    - name: fore_fuselage
      role: fore_fuselage
      attach_m: [0, 0, 0]
      distribution:
        element_count: 10
        length_m: 6.5
        mass_per_length_kg_per_m: [420, 260]
        torsional_inertia_per_length_kg_m: [200, 60]
        rotary_inertia_per_length_kg_m: [150, 40]
        ei_y_N_m2: [2.0e8, 2.5e7]
        ei_z_N_m2: [2.0e8, 2.5e7]
        gj_N_m2: [1.6e8, 2.0e7]
    - name: aft_fuselage
      role: aft_fuselage
      attach_m: [0, 0, 0]
      distribution:
        element_count: 10
        length_m: 7.1
        mass_per_length_kg_per_m: [230, 80]
        torsional_inertia_per_length_kg_m: [110, 15]
        rotary_inertia_per_length_kg_m: [80, 10]
        ei_y_N_m2: [2.0e8, 1.5e7]
        ei_z_N_m2: [2.0e8, 1.5e7]
        gj_N_m2: [1.6e8, 1.2e7]
      point_masses:
        - {description: left engine, station_m: 3.55, mass_kg: 300, cg_offset_y_m: -1.15, cg_offset_z_m: 0.5, inertia_yy_kg_m2: 40, inertia_zz_kg_m2: 40}
        - {description: right engine, station_m: 3.55, mass_kg: 300, cg_offset_y_m: 1.15, cg_offset_z_m: 0.5, inertia_yy_kg_m2: 40, inertia_zz_kg_m2: 40}
    - name: right_wing
      role: right_wing
      attach_m: [0.1, 0.8, -0.6]
      sweep_deg: 1.5
      dihedral_deg: 4
      incidence_deg: 2
      distribution:
        element_count: 10
        length_m: 7.15
        mass_per_length_kg_per_m: [190, 60]
        cg_offset_y_m: 0.1
        torsional_inertia_per_length_kg_m: [40, 5]
        rotary_inertia_per_length_kg_m: [2, 0.5]
        ei_normal_N_m2: [2.6e7, 1.8e6]
        gj_N_m2: [1.5e7, 1.0e6]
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
      attach_m: [0.1, -0.8, -0.6]
      sweep_deg: 1.5
      dihedral_deg: 4
      incidence_deg: 2
      distribution:
        element_count: 10
        length_m: 7.15
        mass_per_length_kg_per_m: [190, 60]
        cg_offset_y_m: 0.1
        torsional_inertia_per_length_kg_m: [40, 5]
        rotary_inertia_per_length_kg_m: [2, 0.5]
        ei_normal_N_m2: [2.6e7, 1.8e6]
        gj_N_m2: [1.5e7, 1.0e6]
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
      attach_m: [6.6, 0.3, 0.6]
      sweep_deg: 10
      dihedral_deg: 9
      incidence_deg: -2
      downwash_gradient: 0.35
      distribution:
        element_count: 5
        length_m: 2.6
        mass_per_length_kg_per_m: [22, 12]
        cg_offset_y_m: 0.05
        torsional_inertia_per_length_kg_m: [3, 1]
        ei_normal_N_m2: [8.0e6, 1.0e6]
        gj_N_m2: [5.0e6, 6.0e5]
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
      attach_m: [6.6, -0.3, 0.6]
      sweep_deg: 10
      dihedral_deg: 9
      incidence_deg: -2
      downwash_gradient: 0.35
      distribution:
        element_count: 5
        length_m: 2.6
        mass_per_length_kg_per_m: [22, 12]
        cg_offset_y_m: 0.05
        torsional_inertia_per_length_kg_m: [3, 1]
        ei_normal_N_m2: [8.0e6, 1.0e6]
        gj_N_m2: [5.0e6, 6.0e5]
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
      attach_m: [5.6, 0, 0.7]
      sweep_deg: 35
      distribution:
        element_count: 5
        length_m: 2.5
        mass_per_length_kg_per_m: [36, 20]
        cg_offset_y_m: 0.05
        torsional_inertia_per_length_kg_m: [5, 1.5]
        ei_normal_N_m2: [1.2e7, 1.5e6]
        gj_N_m2: [8.0e6, 1.0e6]
      strips:
        strip_count: 5
        to_m: 2.5
        chord_m: [2.2, 1.1]
        lift_slope_per_rad: 3.5
        cd0: 0.01
        ref_axis_chord_fraction: 0.4
        control_effectiveness: 0.5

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
monitoring_stations:
  - {name: wing_root_right, beam: right_wing, station_m: 0.0}
  - {name: wing_mid_right, beam: right_wing, station_m: 3.575}
  - {name: aft_fuselage_engines, beam: aft_fuselage, station_m: 3.55, axes: body}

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
# 0.7 m at the tail cone (the beam stiffness above falls as radius^3).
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
# 100 kg of the aft fuselage beam's section masses above are its structure
# (skins and frames); the condensed structure of each design replaces it,
# the rest (systems, furnishing, the engines' pylons) stays.
study:
  concepts: [sandwich, stiffened]
  max_iterations: 6
  mass_tolerance: 0.01
  root_load_tolerance: 0.02
  layout_tolerance_m: 0.02
  layout_keep_tolerance: 0.02     # keep last iteration's pitch if at most 2 % heavier per length
  layout_search_tolerance: 0.02   # loads moved less than 2 % along the aft fuselage: keep the layout, no pitch search
  loads_reuse_tolerance: 0.005
  structural_mass_in_beam_kg: 100
