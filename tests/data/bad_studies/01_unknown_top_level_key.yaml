# expect: 3: key 'levls': unknown key (allowed here: kind, name, case, set
case: ../../../examples/study/hourglass.yaml
levls: [0.17, 1.0]
