# End-to-end tests: a real graindemd process on loopback and the real graindem client.
