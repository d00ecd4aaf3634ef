# One input for every method (lfd's default, the earlier T2 reading): the resample stage as configured
# (conf/resample/time.yaml: 200 points uniform in time; conf/resample/ss.yaml: the SS samples)
#   lfd -m experiment=t2 t2_inputs=common
