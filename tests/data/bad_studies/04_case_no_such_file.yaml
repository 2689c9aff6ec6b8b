# expect: 2: key 'case': no such file: /
case: no_such_case.yaml
