+note: hello
seed: 3
