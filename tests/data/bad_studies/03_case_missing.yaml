# expect: 2: key 'case': missing required key (the scenario case file)
name: no case
levels: [0.17, 1.0]
