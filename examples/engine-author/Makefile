# The triclast reference client: C11, the C library only.  Works in the checkout and in a copy of this folder.
#   make                 build ./triclast-ref
#   make vectors         check the test vectors: the checkout's docs/vectors/triclast-vectors.json when this
#                        folder is still in the checkout, else ./triclast-vectors.json, written by make_vectors.py
#                        (which needs triclast importable by $(PYTHON))
#   make suite           write triclast's built-in golden suite into $(SUITE) and check all of it
#                        (needs the triclast command: $(TRICLAST))
# Every setting can be given on the command line, e.g.
#   make suite TRICLAST="python3 -m triclast" SUITE=/tmp/goldens
CC ?= cc
CFLAGS ?= -std=c11 -O2 -Wall -Wextra -pedantic
PYTHON ?= python3
TRICLAST ?= triclast
SUITE ?= goldens
VECTORS ?= $(firstword $(wildcard ../../docs/vectors/triclast-vectors.json) triclast-vectors.json)

triclast-ref: triclast_ref.c sha256.c sha256.h
	$(CC) $(CFLAGS) -o $@ triclast_ref.c sha256.c

triclast-vectors.json:
	$(PYTHON) make_vectors.py --out $@

vectors: triclast-ref $(VECTORS)
	./triclast-ref --vectors $(VECTORS)

suite: triclast-ref
	$(TRICLAST) golden --suite $(SUITE) --force --quiet
	@status=0; for d in $(SUITE)/*/; do ./triclast-ref $$d || status=1; done; exit $$status

clean:
	rm -f triclast-ref

.PHONY: vectors suite clean
