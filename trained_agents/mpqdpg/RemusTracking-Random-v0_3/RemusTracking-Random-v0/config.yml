normalize: false
