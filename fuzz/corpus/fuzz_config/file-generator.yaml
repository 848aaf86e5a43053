name: fuzz-file
methods: [sa-c1]
generator: {kind: file, path: data/paper-fig1.csv, format: matrix}
