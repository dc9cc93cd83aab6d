# Success-rate floors of the CI regression campaign (tests/regression/README.md).
# Set by `conisim regress campaign.h5 --floors floors.yaml --write` at commit 9f1b8ad98d16288face4ba08acc7f6a9057da070, 2026-12-15T02:13:40Z.
# floor = measured - slack: a change that turns more than `slack` of a planner's successes
# into failures fails ctest. Refresh only with a reason stated in the commit.
campaign: "regression 0920524dcb750f28"
slack: 2
floors:
  coni_oa: {floor: 9, measured: 11, trials: 20}
  ego_planner: {floor: 8, measured: 10, trials: 20}
  vo: {floor: 11, measured: 13, trials: 20}
  avo: {floor: 12, measured: 14, trials: 20}
