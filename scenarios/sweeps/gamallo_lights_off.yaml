# Gamallo et al.'s global localization over gamallo_domus_sweep's 500 poses against the share of
# the Domus hall's 30 ceiling lights switched off (`lights_off: {share: S}`, drawn per seed; the
# base scenario has every light on, so the key is added). 10 seeds a cell: 5,000 poses per share
# (docs/sweeps.md). Run at full size: docs/results/sweeps.md.
#   omnisim sweep scenarios/sweeps/gamallo_lights_off.yaml --out out/sweeps/gamallo_lights_off
#   omnisim merge out/sweeps/gamallo_lights_off       # plots/: the errors below against the share
#   omnisim report out/sweeps/gamallo_lights_off --out gamallo_lights_off.html
scenario: gamallo_domus_sweep
seeds: {from: 1, to: 10}
axes:
  lights_off.share: [0, 0.1, 0.2, 0.3]
# The base scenario has no expect:, so the plotted metrics are named: the extended search's and
# the paper's failure rate (the share of the images whose position error exceeds 1 m) and their
# mean and 95th-percentile position error.
plots: [gamallo.global.failure_rate, gamallo.paper.failure_rate,
        gamallo.global.position_error_m.mean, gamallo.global.position_error_m.p95,
        gamallo.paper.position_error_m.mean, gamallo.paper.position_error_m.p95]
