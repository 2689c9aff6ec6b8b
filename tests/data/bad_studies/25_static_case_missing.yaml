# expect: 7: key 'static[0].case': no such file
case: ../../../examples/study/hourglass.yaml
calibration: []
centrifuge: false
static:
  - name: bulk density
    case: no/such/case.yaml
    key: bulk_density_g_per_cm3
