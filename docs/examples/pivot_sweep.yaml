# A pivot-onset sweep: both fingertip shapes, the bar gripped 10 to 30 mm from its centre of mass,
# with the soft finger and with Bullet's own friction (12 trials).
#   softfinger sweep --spec docs/examples/pivot_sweep.yaml --output pivot --jobs 2
name: pivot onsets over the offset
scenario: pivot
fingertip: [hemicylinder, hemisphere]
friction: [soft, native]
offset: {from: 0.01, to: 0.03, count: 3}
