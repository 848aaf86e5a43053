base: /dev/zero
name: fuzz-base-device
methods: [sa-c1]
generator: {kind: file, path: /dev/zero}
