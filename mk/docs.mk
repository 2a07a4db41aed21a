# mk/docs.mk - the repository's own documents (docs/DESIGN.md, docs/REFERENCES.md).
#
# make test runs scripts/check_citations.py (through EXTRA_TEST_SCRIPTS): every DESIGN citation
# in the tree names a heading of docs/DESIGN.md, every thesis section (§x.y) a row of
# docs/REFERENCES.md, and no file holds more legacy spellings than scripts/citations_legacy.txt
# allows. scripts/normalize_citations.py rewrites the legacy spellings (in place, idempotent).
EXTRA_TEST_SCRIPTS += scripts/check_citations.py

.PHONY: check-citations
check-citations:
	@scripts/check_citations.py
