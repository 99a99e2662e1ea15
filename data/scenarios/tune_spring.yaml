# Gain tuning on an undamped flat spring (data/phantoms/spring.yaml, 5000 N/m; `tune --stiff
# 300,0,3000` adds 300 and 3000 N/m): the HRC scan with the default controller configuration,
# the probe handed over 5 mm above it, as tune_belly.yaml. What the tuned gains must hold
# besides the phantoms (issue 22): contact that nothing but the controller damps.
name: tune_spring
phantom: spring
operator: volunteer_a
mode: hybrid
duration_s: 30
seed: 1
start: {height_m: 0.005}
controller: ../config/controller.yaml
params: ../params/paper.yaml
load: truth
