# Tests of renderer/.
