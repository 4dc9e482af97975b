# The triclast reference client: C11, the C library only.
#   make                 build ./triclast-ref
#   make vectors         check the test vectors (docs/vectors/triclast-vectors.json)
#   make suite           write triclast's built-in golden suite and check all of it
#                        (needs triclast: python -m triclast golden --suite DIR)
CC ?= cc
CFLAGS ?= -std=c11 -O2 -Wall -Wextra -pedantic
PYTHON ?= python3
SUITE ?= goldens

triclast-ref: triclast_ref.c sha256.c sha256.h
	$(CC) $(CFLAGS) -o $@ triclast_ref.c sha256.c

vectors: triclast-ref
	./triclast-ref --vectors ../../docs/vectors/triclast-vectors.json

suite: triclast-ref
	$(PYTHON) -m triclast golden --suite $(SUITE) --force
	@status=0; for d in $(SUITE)/*/; do ./triclast-ref $$d || status=1; done; exit $$status

clean:
	rm -f triclast-ref

.PHONY: vectors suite clean
