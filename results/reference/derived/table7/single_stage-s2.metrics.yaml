episodes: 2000
collisions:
  count: 577
  of: 2000
  rate: 0.2885
  low: 0.26906427669859123
  high: 0.3087466343013786
coverage: 0.5414944531249991
tracking_success:
  count: 0
  of: 2000
  rate: 0.0
  low: 0.0
  high: 0.001917047281252934
found:
  count: 1620
  of: 2000
  rate: 0.81
  low: 0.7922188962409942
  high: 0.826592534444629
mean_steps_to_find: 282.3117283950617
tracked:
  count: 60
  of: 2000
  rate: 0.03
  low: 0.02337785471293825
  high: 0.03842416973143951
mean_steps_to_track: 491.0833333333333
mean_return: 0.0
mean_steps: 832.1675
