campaign: {name: flow, base: base.yaml, trials: 1, time_series: failures, matrix: [{axis: goal, key: task.point_N, values: [[1, 0, 0.5], [0, 1, 0.5]]}]}
