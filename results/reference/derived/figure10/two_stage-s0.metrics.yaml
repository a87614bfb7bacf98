episodes: 10000
seed: 0
collisions:
  count: 1106
  of: 10000
  rate: 0.1106
  low: 0.10460173485717725
  high: 0.11689732307390568
coverage: 0.8347659999999991
tracking_success:
  count: 6039
  of: 10000
  rate: 0.6039
  low: 0.5942759572540791
  high: 0.6134442478844943
found:
  count: 9719
  of: 10000
  rate: 0.9719
  low: 0.9684753390106027
  high: 0.9749622433271528
mean_steps_to_find: 198.55633295606543
reached_safely:
  count: 8755
  of: 10000
  rate: 0.8755
  low: 0.8688846018031403
  high: 0.8818270154204814
mean_steps_to_track: 266.8555111364934
reached_any:
  count: 9544
  of: 10000
  rate: 0.9544
  low: 0.9501337754190674
  high: 0.9583172468616618
mean_return: 0.0
mean_steps: 946.3455
