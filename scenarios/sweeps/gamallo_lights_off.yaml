# Gamallo et al.'s global localization over gamallo_domus_sweep's 500 poses against the share of
# the Domus hall's 30 ceiling lights switched off (`lights_off: {share: S}`, drawn per seed; the
# base scenario has every light on, so the key is added). 10 seeds a cell: 5,000 poses per share
# (docs/sweeps.md). Not run yet: no results in docs/results.
#   omnisim sweep scenarios/sweeps/gamallo_lights_off.yaml --out out/sweeps/gamallo_lights_off
#   omnisim merge out/sweeps/gamallo_lights_off
scenario: gamallo_domus_sweep
seeds: {from: 1, to: 10}
axes:
  lights_off.share: [0, 0.1, 0.2, 0.3]
