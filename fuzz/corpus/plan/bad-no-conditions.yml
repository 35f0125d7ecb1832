name: x
seeds: 1
conditions: []
