# Tests of noise/.
