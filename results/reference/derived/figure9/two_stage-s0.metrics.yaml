episodes: 1000
collisions:
  count: 235
  of: 1000
  rate: 0.235
  low: 0.20976558842625362
  high: 0.2622625935710906
coverage: 0.8188062500000004
tracking_success:
  count: 0
  of: 1000
  rate: 0.0
  low: 0.0
  high: 0.0038267584855551234
found:
  count: 913
  of: 1000
  rate: 0.913
  low: 0.8939135189433066
  high: 0.928925578547625
mean_steps_to_find: 198.93866374589265
tracked:
  count: 59
  of: 1000
  rate: 0.059
  low: 0.04601429821280047
  high: 0.07536090277145915
mean_steps_to_track: 549.8983050847457
mean_return: 0.0
mean_steps: 872.573
