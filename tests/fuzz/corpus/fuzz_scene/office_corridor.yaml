# Office corridor, 20 x 2.4 m, 2.7 m high: drywall sides with door recesses (metal frames), radiators,
# a fire extinguisher, a pillar and a bench. Long and self-similar: hard for scan matching.
name: office_corridor
description: "20 x 2.4 m office corridor with doors, radiators and a pillar"
materials:
  drywall: {reflectivity: 0.02, specular: 0.22, roughness_deg: 8, roughness_mm: 0.4, scatterers_per_m2: 1.2, scatterer_rcs_dbsm: -9}
  floor: {reflectivity: 0.02, specular: 0.2, roughness_deg: 4, roughness_mm: 0.3, scatterers_per_m2: 0.1, scatterer_rcs_dbsm: -15}
  concrete: {reflectivity: 0.03, specular: 0.25, roughness_deg: 6, roughness_mm: 0.6, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -8}
  metal: {reflectivity: 0.3, specular: 0.85, roughness_deg: 3, roughness_mm: 0.05, scatterers_per_m2: 6, scatterer_rcs_dbsm: -3}
  wood: {reflectivity: 0.08, specular: 0.3, roughness_deg: 15, roughness_mm: 0.5, scatterers_per_m2: 1.5, scatterer_rcs_dbsm: -10}
floor: {material: floor, z: 0.0}
ceiling: {material: drywall, z: 2.7}
objects:
  - {type: wall, name: wall_south, from: [0, 0], to: [20, 0], height: 2.7, material: drywall}
  - {type: wall, name: wall_north, from: [20, 2.4], to: [0, 2.4], height: 2.7, material: drywall}
  - {type: wall, name: end_west, from: [0, 2.4], to: [0, 0], height: 2.7, material: concrete}
  - {type: wall, name: end_east, from: [20, 0], to: [20, 2.4], height: 2.7, material: concrete}
  - {type: box, name: door_s1, center: [3.0, 0.03, 1.05], size: [1.0, 0.06, 2.1], material: metal}
  - {type: box, name: door_s2, center: [9.5, 0.03, 1.05], size: [1.0, 0.06, 2.1], material: metal}
  - {type: box, name: door_s3, center: [16.0, 0.03, 1.05], size: [1.0, 0.06, 2.1], material: metal}
  - {type: box, name: door_n1, center: [6.0, 2.37, 1.05], size: [1.0, 0.06, 2.1], material: metal}
  - {type: box, name: door_n2, center: [13.0, 2.37, 1.05], size: [1.0, 0.06, 2.1], material: metal}
  - {type: box, name: radiator_1, center: [1.5, 2.33, 0.45], size: [1.2, 0.1, 0.6], material: metal}
  - {type: box, name: radiator_2, center: [11.0, 0.07, 0.45], size: [1.2, 0.1, 0.6], material: metal}
  - {type: box, name: radiator_3, center: [18.0, 2.33, 0.45], size: [1.2, 0.1, 0.6], material: metal}
  - {type: box, name: pillar, center: [8.0, 2.2, 1.35], size: [0.4, 0.4, 2.7], material: concrete}
  - {type: box, name: bench, center: [14.5, 0.3, 0.225], size: [1.5, 0.4, 0.45], material: wood}
  - {type: cylinder, name: extinguisher, center: [4.6, 2.28], radius: 0.08, z: [0.2, 0.8], segments: 12, material: metal}
  - {type: cylinder, name: bin, center: [17.0, 0.25], radius: 0.16, z: [0, 0.55], segments: 16, material: metal}
