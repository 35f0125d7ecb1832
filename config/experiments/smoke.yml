# A tiny experiment for the tests of `thicket experiment`: the known-obstacle loop (no depth
# model needed) in high and low clutter, 2 seeds x 20 m each. Format: docs/cli.md.
name: smoke
description: Known obstacles in high and low clutter, 2 seeds x 20 m (a test, not a result).
settings:
  sim.flight.distance_m: 20  # per run
  control.pursuit.max_speed_m_s: 2
seeds: 2           # seeds 1 and 2
defaults:
  perception: known-obstacles
  pose: groundtruth
conditions:
  - name: high
    label: High clutter
    settings: {world.generator.density_per_m2: 0.0277778}   # one tree per 36 m^2
  - name: low
    label: Low clutter
    settings: {world.generator.density_per_m2: 0.0069444}   # one tree per 144 m^2
# Paired over the seeds both flew: table.md's exact test of the intervention counts.
comparisons:
  - {a: high, b: low}
