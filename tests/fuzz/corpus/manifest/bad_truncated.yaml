takes: [a
