-1e3 0 0 1 0.01   # comment

2.5e2 1 0 0 1
