# Stability maps: hold or slip of the 0.2 kg bar over grip force x offset (hold) and over grip
# force x wrist angle (wrist-rotate held at an angle), both fingertip shapes, with the soft finger
# and with Bullet's own friction (100 trials, about 20 s with --jobs 2). With its default rolling
# friction Bullet's grasp turns the light fingertips with the bar and slips at every grip force
# (README); the soft finger's rows show the model's boundary.
#   softfinger sweep --spec docs/examples/stability_map.yaml --output map --jobs 2 --map docs/figures
name: stability maps
fingertip: [hemicylinder, hemisphere]
friction: [soft, native]
trials:
  - scenario: hold
    object: bar
    offset: {from: 0, to: 0.03, count: 4}
    grip_force: {from: 2, to: 14, count: 4}
  - scenario: wrist-rotate
    wrist_angle: {from: 10, to: 50, count: 3}
    grip_force: [3, 6, 9]
