# Pivot onsets with the grasp perturbed at random: the bar gripped 20 mm from its centre of mass,
# each trial shifted by up to 2 mm along the bar's x and z and turned by up to 5 degrees about the
# grip axis, 8 draws per fingertip shape (16 trials), the same draws on any machine for seed 7.
#   softfinger sweep --spec docs/examples/perturbed_pivot_sweep.yaml --output perturbed --jobs 2
name: pivot onsets, perturbed grasps
scenario: pivot
fingertip: [hemicylinder, hemisphere]
offset: 0.02
perturbation: {position: 0.002, angle: 5, seed: 7}
samples: 8
