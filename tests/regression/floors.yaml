# Success-rate floors of the CI regression campaign (tests/regression/README.md).
# Set by `conisim regress campaign.h5 --floors floors.yaml --write` at commit 2aec8f3ec7dc2e862fe1ee953c9e939a035bc860-dirty, 2026-12-19T19:03:10Z.
# floor = measured - slack: a change that turns more than `slack` of a planner's successes
# into failures fails ctest. Refresh only with a reason stated in the commit.
# Every other planner must also beat `reference` paired over the same trials (exact
# McNemar, two-sided p < alpha, pooled over the cells).
campaign: "regression 6b1e631fad324f21"
scoring: "Scoring: re-scored from the records: a collision when the UAV's sphere came within 0.1 m of an obstacle."
slack: 2
reference: none
alpha: 0.05
floors:
  coni_oa: {floor: 23, measured: 25, trials: 30, must_beat_reference: true}
  ego_planner: {floor: 8, measured: 10, trials: 30, must_beat_reference: false}
  vo: {floor: 26, measured: 28, trials: 30, must_beat_reference: true}
  avo: {floor: 26, measured: 28, trials: 30, must_beat_reference: true}
  none: {floor: 5, measured: 7, trials: 30}
