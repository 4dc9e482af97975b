/* triclast_ref.c: a reference client for triclast golden sets (model contract 1).
 *
 * Given a golden folder written by `triclast golden`, it checks, from the
 * folder and the documentation alone (docs/formats.md, docs/model.md,
 * docs/checking-an-engine.md):
 *
 *   - the manifest and the SHA-256 of every file it lists;
 *   - the random stream: PCG64 started from golden.json's state and
 *     increment reproduces every b of tape.jsonl (R14);
 *   - the canonical hash (R20) of start.json, every snapshot and state.json;
 *   - the replay of events.jsonl from start.json (R3, R4, R5, R6, R12):
 *     removals at k = (b n) >> 53, exact drops, fresh rows, splits, the
 *     constraints recorded at rest (R9), and the hash at every snapshot and
 *     at the end.
 *
 * It does not compute falls (maxfall, R7) or fracture probabilities
 * (R15-R17): the event log says what happened, the client checks that the
 * log, applied with exact arithmetic, gives the recorded states.
 *
 * Build:  cc -std=c11 -O2 -Wall -Wextra -pedantic -o triclast-ref triclast_ref.c sha256.c
 * Run:    ./triclast-ref GOLDEN_DIR          (exit 0 all ok, 1 a check failed, 2 unreadable)
 *         ./triclast-ref --vectors FILE.json (the language-neutral test vectors)
 *
 * Only the C library is used.  Coordinates are dyadic rationals num / 2^e
 * with an arbitrary-precision num (section 2) and an unbounded e, as the
 * contract requires (R2); nothing is rounded.
 *
 * Sections: 1 utilities, 2 big integers, 3 dyadic rationals (R2), 4 JSON
 * reader, 5 PCG64 (R14), 6 states and the canonical hash (R20), 7 the
 * geometry of the log: normalisation (R3), moves (R6), splits (R4), rows
 * (R5), 8 checking a golden folder, 9 the test vectors, 10 main.
 */
#include <errno.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sha256.h"

/* ================================================================ 1 utilities */

static void die(const char *fmt, ...)
{
    va_list ap;
    fputs("triclast-ref: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    exit(2);
}

static void *xrealloc(void *p, size_t n)
{
    void *q = realloc(p, n ? n : 1);
    if (!q)
        die("out of memory");
    return q;
}

static char *xstrdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = xrealloc(NULL, n);
    memcpy(d, s, n);
    return d;
}

/* The whole file; NULL and errno set when it cannot be read. */
static char *read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t n = 0, cap = 0;
    if (!f)
        return NULL;
    for (;;) {
        size_t got;
        if (n + 65536 + 1 > cap) {
            cap = (n + 65536 + 1) * 2;
            buf = xrealloc(buf, cap);
        }
        got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0)
            break;
    }
    if (ferror(f)) {
        int e = errno;
        fclose(f);
        free(buf);
        errno = e ? e : EIO;
        return NULL;
    }
    fclose(f);
    buf[n] = '\0';
    *len = n;
    return buf;
}

static char *path_join(const char *dir, const char *rel)
{
    size_t a = strlen(dir), b = strlen(rel);
    char *p = xrealloc(NULL, a + b + 2);
    memcpy(p, dir, a);
    p[a] = '/';
    memcpy(p + a + 1, rel, b + 1);
    return p;
}

/* A growable text buffer. */
typedef struct {
    char *s;
    size_t n, cap;
} Buf;

static void buf_put(Buf *b, const char *s, size_t n)
{
    if (b->n + n + 1 > b->cap) {
        b->cap = (b->n + n + 1) * 2;
        b->s = xrealloc(b->s, b->cap);
    }
    memcpy(b->s + b->n, s, n);
    b->n += n;
    b->s[b->n] = '\0';
}

static void buf_puts(Buf *b, const char *s) { buf_put(b, s, strlen(s)); }

static void buf_int(Buf *b, long long v)
{
    char t[32];
    int n = snprintf(t, sizeof t, "%lld", v);
    buf_put(b, t, (size_t)n);
}

/* Check results: one line each, "ok   ..." or "FAIL ...". */
static int n_ok, n_fail;

static void report(int ok, const char *fmt, ...)
{
    va_list ap;
    fputs(ok ? "ok   " : "FAIL ", stdout);
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    fputc('\n', stdout);
    fflush(stdout);
    if (ok)
        n_ok++;
    else
        n_fail++;
}

/* ============================================================ 2 big integers */
/* Sign and magnitude, 32-bit limbs, least significant first; zero has n = 0
 * and neg = 0.  Only what the client needs: decimal in and out, addition,
 * shifts, and division by a small number (the period W). */

typedef struct {
    int neg;
    size_t n, cap;
    uint32_t *d;
} Big;

static void big_init(Big *a) { a->neg = 0; a->n = a->cap = 0; a->d = NULL; }
static void big_free(Big *a) { free(a->d); big_init(a); }

static void big_reserve(Big *a, size_t n)
{
    if (n > a->cap) {
        size_t c = a->cap ? a->cap : 4;
        while (c < n)
            c *= 2;
        a->d = xrealloc(a->d, c * sizeof *a->d);
        a->cap = c;
    }
}

static void big_trim(Big *a)
{
    while (a->n && a->d[a->n - 1] == 0)
        a->n--;
    if (!a->n)
        a->neg = 0;
}

static void big_set_u64(Big *a, uint64_t v)
{
    big_reserve(a, 2);
    a->neg = 0;
    a->d[0] = (uint32_t)v;
    a->d[1] = (uint32_t)(v >> 32);
    a->n = 2;
    big_trim(a);
}

static void big_set_i64(Big *a, int64_t v)
{
    uint64_t m = v < 0 ? (uint64_t)0 - (uint64_t)v : (uint64_t)v;
    big_set_u64(a, m);
    a->neg = v < 0 && a->n;
}

static void big_copy(Big *dst, const Big *src)
{
    if (dst == src)
        return;
    big_reserve(dst, src->n);
    if (src->n)
        memcpy(dst->d, src->d, src->n * sizeof *src->d);
    dst->n = src->n;
    dst->neg = src->neg;
}

static int big_is_zero(const Big *a) { return a->n == 0; }

static int big_cmp_mag(const Big *a, const Big *b)
{
    size_t i;
    if (a->n != b->n)
        return a->n < b->n ? -1 : 1;
    for (i = a->n; i-- > 0;)
        if (a->d[i] != b->d[i])
            return a->d[i] < b->d[i] ? -1 : 1;
    return 0;
}

static int big_eq(const Big *a, const Big *b) { return a->neg == b->neg && big_cmp_mag(a, b) == 0; }

/* r = |a| + |b| (r distinct from a and b) */
static void mag_add(Big *r, const Big *a, const Big *b)
{
    size_t n = a->n > b->n ? a->n : b->n, i;
    uint64_t carry = 0;
    big_reserve(r, n + 1);
    for (i = 0; i < n; i++) {
        uint64_t s = carry + (i < a->n ? a->d[i] : 0) + (i < b->n ? b->d[i] : 0);
        r->d[i] = (uint32_t)s;
        carry = s >> 32;
    }
    r->d[n] = (uint32_t)carry;
    r->n = n + 1;
}

/* r = |a| - |b| with |a| >= |b| (r distinct from a and b) */
static void mag_sub(Big *r, const Big *a, const Big *b)
{
    size_t i;
    int64_t borrow = 0;
    big_reserve(r, a->n);
    for (i = 0; i < a->n; i++) {
        int64_t s = (int64_t)a->d[i] - (i < b->n ? (int64_t)b->d[i] : 0) - borrow;
        borrow = s < 0;
        r->d[i] = (uint32_t)(s + (borrow ? ((int64_t)1 << 32) : 0));
    }
    r->n = a->n;
}

/* r = a + b; r may be a or b */
static void big_add(Big *r, const Big *a, const Big *b)
{
    Big t;
    big_init(&t);
    if (a->neg == b->neg) {
        mag_add(&t, a, b);
        t.neg = a->neg;
    } else if (big_cmp_mag(a, b) >= 0) {
        mag_sub(&t, a, b);
        t.neg = a->neg;
    } else {
        mag_sub(&t, b, a);
        t.neg = b->neg;
    }
    big_trim(&t);
    big_free(r);
    *r = t;
}

static void big_sub(Big *r, const Big *a, const Big *b)
{
    Big nb = *b; /* shares the limbs, read only */
    nb.neg = b->n ? !b->neg : 0;
    big_add(r, a, &nb);
}

/* r = a * 2^k; r may be a */
static void big_shl(Big *r, const Big *a, size_t k)
{
    Big t;
    size_t w = k / 32, i;
    unsigned s = (unsigned)(k % 32);
    big_init(&t);
    if (!a->n) {
        big_free(r);
        return;
    }
    big_reserve(&t, a->n + w + 1);
    memset(t.d, 0, (a->n + w + 1) * sizeof *t.d);
    for (i = 0; i < a->n; i++) {
        uint64_t v = (uint64_t)a->d[i] << s;
        t.d[i + w] |= (uint32_t)v;
        t.d[i + w + 1] |= (uint32_t)(v >> 32);
    }
    t.n = a->n + w + 1;
    t.neg = a->neg;
    big_trim(&t);
    big_free(r);
    *r = t;
}

/* r = floor(a / 2^k) (towards minus infinity); r may be a */
static void big_shr_floor(Big *r, const Big *a, size_t k)
{
    Big t;
    size_t w = k / 32, i;
    unsigned s = (unsigned)(k % 32);
    int lost = 0;
    big_init(&t);
    if (w >= a->n) {
        lost = a->n != 0;
    } else {
        big_reserve(&t, a->n - w);
        for (i = 0; i < w; i++)
            lost |= a->d[i] != 0;
        if (s)
            lost |= (a->d[w] & ((1u << s) - 1)) != 0;
        for (i = w; i < a->n; i++) {
            uint64_t v = a->d[i] >> s;
            if (s && i + 1 < a->n)
                v |= (uint64_t)a->d[i + 1] << (32 - s);
            t.d[i - w] = (uint32_t)v;
        }
        t.n = a->n - w;
    }
    t.neg = a->neg;
    big_trim(&t);
    if (a->neg && lost) { /* floor of a negative number: one more in magnitude */
        Big one;
        big_init(&one);
        big_set_i64(&one, -1);
        if (!t.n)
            big_copy(&t, &one);
        else
            big_add(&t, &t, &one);
        big_free(&one);
    }
    big_free(r);
    *r = t;
}

/* number of trailing zero bits of a nonzero a */
static size_t big_ctz(const Big *a)
{
    size_t i = 0, k = 0;
    uint32_t v;
    while (a->d[i] == 0)
        i++;
    v = a->d[i];
    while (!(v & 1)) {
        v >>= 1;
        k++;
    }
    return 32 * i + k;
}

static size_t big_bits(const Big *a)
{
    size_t b;
    uint32_t top;
    if (!a->n)
        return 0;
    top = a->d[a->n - 1];
    b = 32 * (a->n - 1);
    while (top) {
        top >>= 1;
        b++;
    }
    return b;
}

/* |a| = |a| * m + c */
static void mag_mul_add_small(Big *a, uint32_t m, uint32_t c)
{
    uint64_t carry = c;
    size_t i;
    for (i = 0; i < a->n; i++) {
        uint64_t v = (uint64_t)a->d[i] * m + carry;
        a->d[i] = (uint32_t)v;
        carry = v >> 32;
    }
    if (carry) {
        big_reserve(a, a->n + 1);
        a->d[a->n++] = (uint32_t)carry;
    }
}

/* |a| = |a| / m, returns |a| mod m */
static uint32_t mag_divmod_small(Big *a, uint32_t m)
{
    uint64_t rem = 0;
    size_t i;
    for (i = a->n; i-- > 0;) {
        uint64_t v = (rem << 32) | a->d[i];
        a->d[i] = (uint32_t)(v / m);
        rem = v % m;
    }
    big_trim(a);
    return (uint32_t)rem;
}

/* r = floor(a / m) for 0 < m < 2^32; r may be a */
static void big_floordiv_small(Big *r, const Big *a, uint32_t m)
{
    int neg = a->neg;
    uint32_t rem;
    big_copy(r, a);
    r->neg = 0;
    rem = mag_divmod_small(r, m);
    if (neg && rem)
        mag_mul_add_small(r, 1, 1);
    r->neg = neg && r->n;
}

/* Decimal digits (no sign) into a; 0 when s is not all digits. */
static int big_from_dec(Big *a, const char *s, size_t len)
{
    size_t i;
    big_reserve(a, 1);
    a->n = 0;
    a->neg = 0;
    if (!len)
        return 0;
    for (i = 0; i < len; i++) {
        if (s[i] < '0' || s[i] > '9')
            return 0;
        if (!a->n && s[i] != '0') {
            a->d[0] = (uint32_t)(s[i] - '0');
            a->n = 1;
        } else if (a->n) {
            mag_mul_add_small(a, 10, (uint32_t)(s[i] - '0'));
        }
    }
    return 1;
}

static void big_to_dec(Buf *out, const Big *a)
{
    Big t;
    char *digits;
    size_t n = 0, cap = a->n * 10 + 2;
    if (!a->n) {
        buf_puts(out, "0");
        return;
    }
    big_init(&t);
    big_copy(&t, a);
    t.neg = 0;
    digits = xrealloc(NULL, cap);
    while (t.n) {
        uint32_t r = mag_divmod_small(&t, 1000000000u);
        int k;
        for (k = 0; k < 9; k++) {
            digits[n++] = (char)('0' + r % 10);
            r /= 10;
            if (!t.n && !r)
                break;
        }
    }
    if (a->neg)
        buf_puts(out, "-");
    while (n-- > 0)
        buf_put(out, &digits[n], 1);
    free(digits);
    big_free(&t);
}

/* ===================================================== 3 dyadic rationals (R2) */
/* value = n / 2^e, always reduced: e = 0 or n odd (zero is 0 / 2^0).  The
 * exponent e is unbounded by the contract; a size_t holds any exponent whose
 * numerator fits in memory. */

typedef struct {
    Big n;
    size_t e;
} Dy;

static void dy_init(Dy *a) { big_init(&a->n); a->e = 0; }
static void dy_free(Dy *a) { big_free(&a->n); a->e = 0; }
static void dy_copy(Dy *d, const Dy *s) { big_copy(&d->n, &s->n); d->e = s->e; }

static void dy_reduce(Dy *a)
{
    size_t z;
    if (big_is_zero(&a->n)) {
        a->e = 0;
        return;
    }
    z = big_ctz(&a->n);
    if (z > a->e)
        z = a->e;
    if (z) {
        big_shr_floor(&a->n, &a->n, z);
        a->e -= z;
    }
}

static int dy_eq(const Dy *a, const Dy *b) { return a->e == b->e && big_eq(&a->n, &b->n); }

/* r = a + sign * b (sign +1 or -1); r may be a or b */
static void dy_addsub(Dy *r, const Dy *a, const Dy *b, int sign)
{
    Big x, y;
    size_t e = a->e > b->e ? a->e : b->e;
    big_init(&x);
    big_init(&y);
    big_shl(&x, &a->n, e - a->e);
    big_shl(&y, &b->n, e - b->e);
    if (sign > 0)
        big_add(&r->n, &x, &y);
    else
        big_sub(&r->n, &x, &y);
    r->e = e;
    big_free(&x);
    big_free(&y);
    dy_reduce(r);
}

/* r = a / 2 */
static void dy_half(Dy *r, const Dy *a)
{
    dy_copy(r, a);
    if (!big_is_zero(&r->n))
        r->e++;
    dy_reduce(r);
}

static void dy_set_int(Dy *a, int64_t v)
{
    big_set_i64(&a->n, v);
    a->e = 0;
}

/* Parse "num/den" (R20's form: den a positive power of two, any sign on num).
 * Returns NULL or a message. */
static const char *dy_parse(Dy *a, const char *s)
{
    const char *slash = strchr(s, '/');
    const char *num = s;
    int neg = 0;
    Big den;
    size_t bits;
    if (!slash)
        return "not of the form num/den";
    if (*num == '-') {
        neg = 1;
        num++;
    }
    if (!big_from_dec(&a->n, num, (size_t)(slash - num)))
        return "numerator is not an integer";
    big_init(&den);
    if (!big_from_dec(&den, slash + 1, strlen(slash + 1))) {
        big_free(&den);
        return "denominator is not a positive integer";
    }
    bits = big_bits(&den);
    if (!bits || big_ctz(&den) != bits - 1) {
        big_free(&den);
        return "denominator is not a power of two (the coordinate is not dyadic, R2)";
    }
    big_free(&den);
    a->n.neg = neg && a->n.n;
    a->e = bits - 1;
    dy_reduce(a);
    return NULL;
}

/* "num/den", reduced, the denominator always written (R20). */
static void dy_text(Buf *out, const Dy *a)
{
    Big den;
    big_init(&den);
    big_set_u64(&den, 1);
    big_shl(&den, &den, a->e);
    big_to_dec(out, &a->n);
    buf_puts(out, "/");
    big_to_dec(out, &den);
    big_free(&den);
}

/* ============================================================ 4 JSON reader */
/* A small reader for RFC 8259 JSON.  Numbers keep their text (an integer
 * beyond 2^53 is not rounded, a float is read by strtod when asked). */

enum { J_NULL, J_FALSE, J_TRUE, J_NUM, J_STR, J_ARR, J_OBJ };

typedef struct JV JV;
struct JV {
    int t;
    char *s;        /* J_STR: the string; J_NUM: the number's text */
    size_t n;       /* J_ARR, J_OBJ: number of items */
    JV *items;
    char **keys;    /* J_OBJ */
};

typedef struct {
    const char *p, *start, *end;
    int depth;
    char err[160];
} JP;

static int jp_fail(JP *jp, const char *msg)
{
    if (!jp->err[0])
        snprintf(jp->err, sizeof jp->err, "%s at byte %ld", msg, (long)(jp->p - jp->start));
    return 0;
}

static void jp_ws(JP *jp)
{
    while (jp->p < jp->end && (*jp->p == ' ' || *jp->p == '\t' || *jp->p == '\n' || *jp->p == '\r'))
        jp->p++;
}

static void jfree(JV *v)
{
    size_t i;
    free(v->s);
    for (i = 0; i < v->n; i++) {
        jfree(&v->items[i]);
        if (v->keys)
            free(v->keys[i]);
    }
    free(v->items);
    free(v->keys);
    memset(v, 0, sizeof *v);
}

static void put_utf8(Buf *b, unsigned long c)
{
    char t[4];
    if (c < 0x80) {
        t[0] = (char)c;
        buf_put(b, t, 1);
    } else if (c < 0x800) {
        t[0] = (char)(0xc0 | (c >> 6));
        t[1] = (char)(0x80 | (c & 0x3f));
        buf_put(b, t, 2);
    } else if (c < 0x10000) {
        t[0] = (char)(0xe0 | (c >> 12));
        t[1] = (char)(0x80 | ((c >> 6) & 0x3f));
        t[2] = (char)(0x80 | (c & 0x3f));
        buf_put(b, t, 3);
    } else {
        t[0] = (char)(0xf0 | (c >> 18));
        t[1] = (char)(0x80 | ((c >> 12) & 0x3f));
        t[2] = (char)(0x80 | ((c >> 6) & 0x3f));
        t[3] = (char)(0x80 | (c & 0x3f));
        buf_put(b, t, 4);
    }
}

static int jp_hex4(JP *jp, unsigned long *out)
{
    int i;
    *out = 0;
    if (jp->end - jp->p < 4)
        return jp_fail(jp, "truncated \\u escape");
    for (i = 0; i < 4; i++) {
        char c = *jp->p++;
        int v = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
        if (v < 0)
            return jp_fail(jp, "bad \\u escape");
        *out = *out * 16 + (unsigned long)v;
    }
    return 1;
}

static int jp_string(JP *jp, char **out)
{
    Buf b = {NULL, 0, 0};
    jp->p++; /* the opening quote */
    buf_put(&b, "", 0);
    for (;;) {
        char c;
        if (jp->p >= jp->end) {
            free(b.s);
            return jp_fail(jp, "unterminated string");
        }
        c = *jp->p++;
        if (c == '"')
            break;
        if ((unsigned char)c < 0x20) {
            free(b.s);
            return jp_fail(jp, "control character in a string");
        }
        if (c != '\\') {
            buf_put(&b, &c, 1);
            continue;
        }
        if (jp->p >= jp->end) {
            free(b.s);
            return jp_fail(jp, "unterminated string");
        }
        c = *jp->p++;
        switch (c) {
        case '"': case '\\': case '/': buf_put(&b, &c, 1); break;
        case 'b': buf_puts(&b, "\b"); break;
        case 'f': buf_puts(&b, "\f"); break;
        case 'n': buf_puts(&b, "\n"); break;
        case 'r': buf_puts(&b, "\r"); break;
        case 't': buf_puts(&b, "\t"); break;
        case 'u': {
            unsigned long u, lo;
            if (!jp_hex4(jp, &u)) {
                free(b.s);
                return 0;
            }
            if (u >= 0xd800 && u < 0xdc00) {
                if (jp->end - jp->p < 6 || jp->p[0] != '\\' || jp->p[1] != 'u') {
                    free(b.s);
                    return jp_fail(jp, "lone surrogate in \\u escape");
                }
                jp->p += 2;
                if (!jp_hex4(jp, &lo) || lo < 0xdc00 || lo >= 0xe000) {
                    free(b.s);
                    return jp_fail(jp, "bad surrogate pair");
                }
                u = 0x10000 + ((u - 0xd800) << 10) + (lo - 0xdc00);
            }
            put_utf8(&b, u);
            break;
        }
        default:
            free(b.s);
            return jp_fail(jp, "bad escape in a string");
        }
    }
    *out = b.s;
    return 1;
}

static int jp_value(JP *jp, JV *v);

static int jp_number(JP *jp, JV *v)
{
    const char *s = jp->p;
    if (jp->p < jp->end && *jp->p == '-')
        jp->p++;
    if (jp->p >= jp->end || *jp->p < '0' || *jp->p > '9')
        return jp_fail(jp, "bad number");
    if (*jp->p == '0')
        jp->p++;
    else
        while (jp->p < jp->end && *jp->p >= '0' && *jp->p <= '9')
            jp->p++;
    if (jp->p < jp->end && *jp->p == '.') {
        jp->p++;
        if (jp->p >= jp->end || *jp->p < '0' || *jp->p > '9')
            return jp_fail(jp, "bad number");
        while (jp->p < jp->end && *jp->p >= '0' && *jp->p <= '9')
            jp->p++;
    }
    if (jp->p < jp->end && (*jp->p == 'e' || *jp->p == 'E')) {
        jp->p++;
        if (jp->p < jp->end && (*jp->p == '+' || *jp->p == '-'))
            jp->p++;
        if (jp->p >= jp->end || *jp->p < '0' || *jp->p > '9')
            return jp_fail(jp, "bad number");
        while (jp->p < jp->end && *jp->p >= '0' && *jp->p <= '9')
            jp->p++;
    }
    v->t = J_NUM;
    v->s = xrealloc(NULL, (size_t)(jp->p - s) + 1);
    memcpy(v->s, s, (size_t)(jp->p - s));
    v->s[jp->p - s] = '\0';
    return 1;
}

static int jp_word(JP *jp, const char *w, int t, JV *v)
{
    size_t n = strlen(w);
    if ((size_t)(jp->end - jp->p) < n || memcmp(jp->p, w, n) != 0)
        return jp_fail(jp, "unexpected character");
    jp->p += n;
    v->t = t;
    return 1;
}

static int jp_items(JP *jp, JV *v, int obj)
{
    size_t cap = 0;
    char close = obj ? '}' : ']';
    jp->p++;
    v->t = obj ? J_OBJ : J_ARR;
    if (++jp->depth > 200)
        return jp_fail(jp, "nesting deeper than 200");
    jp_ws(jp);
    if (jp->p < jp->end && *jp->p == close) {
        jp->p++;
        jp->depth--;
        return 1;
    }
    for (;;) {
        char *key = NULL;
        if (v->n == cap) {
            cap = cap ? cap * 2 : 8;
            v->items = xrealloc(v->items, cap * sizeof *v->items);
            if (obj)
                v->keys = xrealloc(v->keys, cap * sizeof *v->keys);
        }
        jp_ws(jp);
        if (obj) {
            if (jp->p >= jp->end || *jp->p != '"')
                return jp_fail(jp, "expected a key");
            if (!jp_string(jp, &key))
                return 0;
            jp_ws(jp);
            if (jp->p >= jp->end || *jp->p != ':') {
                free(key);
                return jp_fail(jp, "expected ':'");
            }
            jp->p++;
            v->keys[v->n] = key;
        }
        memset(&v->items[v->n], 0, sizeof v->items[v->n]);
        v->n++; /* counted before parsing so that jfree frees a partial item */
        if (!jp_value(jp, &v->items[v->n - 1]))
            return 0;
        jp_ws(jp);
        if (jp->p < jp->end && *jp->p == ',') {
            jp->p++;
            continue;
        }
        if (jp->p < jp->end && *jp->p == close) {
            jp->p++;
            jp->depth--;
            return 1;
        }
        return jp_fail(jp, obj ? "expected ',' or '}'" : "expected ',' or ']'");
    }
}

static int jp_value(JP *jp, JV *v)
{
    jp_ws(jp);
    if (jp->p >= jp->end)
        return jp_fail(jp, "unexpected end");
    switch (*jp->p) {
    case '{': return jp_items(jp, v, 1);
    case '[': return jp_items(jp, v, 0);
    case '"': v->t = J_STR; return jp_string(jp, &v->s);
    case 't': return jp_word(jp, "true", J_TRUE, v);
    case 'f': return jp_word(jp, "false", J_FALSE, v);
    case 'n': return jp_word(jp, "null", J_NULL, v);
    default: return jp_number(jp, v);
    }
}

/* Parse text[0:len] into v; NULL or the error message (static). */
static const char *json_parse(const char *text, size_t len, JV *v)
{
    static JP jp;
    memset(&jp, 0, sizeof jp);
    memset(v, 0, sizeof *v);
    jp.p = jp.start = text;
    jp.end = text + len;
    if (!jp_value(&jp, v)) {
        jfree(v);
        return jp.err;
    }
    jp_ws(&jp);
    if (jp.p != jp.end) {
        jp_fail(&jp, "text after the JSON value");
        jfree(v);
        return jp.err;
    }
    return NULL;
}

static JV *jget(const JV *o, const char *key)
{
    size_t i;
    if (!o || o->t != J_OBJ)
        return NULL;
    for (i = 0; i < o->n; i++)
        if (strcmp(o->keys[i], key) == 0)
            return &o->items[i];
    return NULL;
}

static const char *jstr(const JV *v) { return v && v->t == J_STR ? v->s : NULL; }

/* An integer number that fits int64 (no fraction, no exponent). */
static int jint(const JV *v, int64_t *out)
{
    const char *s;
    int neg = 0;
    uint64_t m = 0;
    if (!v || v->t != J_NUM)
        return 0;
    s = v->s;
    if (*s == '-') {
        neg = 1;
        s++;
    }
    for (; *s; s++) {
        if (*s < '0' || *s > '9')
            return 0;
        if (m > (UINT64_C(9223372036854775807) - (uint64_t)(*s - '0')) / 10)
            return 0;
        m = m * 10 + (uint64_t)(*s - '0');
    }
    *out = neg ? -(int64_t)m : (int64_t)m;
    return 1;
}

/* A JSON file, or exit 2 naming it. */
static void load_json(const char *path, JV *v)
{
    size_t len;
    const char *err;
    char *text = read_file(path, &len);
    if (!text)
        die("cannot read %s: %s", path, strerror(errno));
    err = json_parse(text, len, v);
    if (err)
        die("%s: invalid JSON: %s", path, err);
    free(text);
}

/* JSON Lines: one object per line, every line ending in '\n'. */
typedef struct {
    char *path, *text, *p;
    size_t len;
    long line;
} JL;

static void jl_open(JL *jl, const char *path)
{
    jl->path = xstrdup(path);
    jl->text = read_file(path, &jl->len);
    if (!jl->text)
        die("cannot read %s: %s", path, strerror(errno));
    if (jl->len && jl->text[jl->len - 1] != '\n')
        die("%s: the last line has no newline (a truncated file)", path);
    jl->p = jl->text;
    jl->line = -1;
}

/* The next line into v; 0 at the end. */
static int jl_next(JL *jl, JV *v)
{
    char *nl;
    const char *err;
    if (jl->p >= jl->text + jl->len)
        return 0;
    nl = memchr(jl->p, '\n', (size_t)(jl->text + jl->len - jl->p));
    jl->line++;
    err = json_parse(jl->p, (size_t)(nl - jl->p), v);
    if (err)
        die("%s line %ld: invalid JSON: %s", jl->path, jl->line, err);
    if (v->t != J_OBJ)
        die("%s line %ld: not a JSON object", jl->path, jl->line);
    jl->p = nl + 1;
    return 1;
}

static void jl_close(JL *jl)
{
    free(jl->text);
    free(jl->path);
}

/* ================================================================ 5 PCG64 (R14) */
/* numpy's PCG64: a 128-bit LCG, state = state * MUL + inc (mod 2^128), with
 * the XSL-RR output.  numpy steps first, then outputs from the new state.
 * The 128-bit arithmetic is done on pairs of 64-bit halves (portable C11). */

typedef struct {
    uint64_t hi, lo;
} U128;

static const U128 PCG_MUL = {UINT64_C(0x2360ED051FC65DA4), UINT64_C(0x4385DF649FCCF645)};

static U128 mul64(uint64_t a, uint64_t b) /* full 64 x 64 -> 128 product */
{
    uint64_t a0 = a & 0xffffffffu, a1 = a >> 32, b0 = b & 0xffffffffu, b1 = b >> 32;
    uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
    U128 r;
    r.lo = (p00 & 0xffffffffu) | (mid << 32);
    r.hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    return r;
}

static U128 u128_mul(U128 a, U128 b) /* mod 2^128 */
{
    U128 r = mul64(a.lo, b.lo);
    r.hi += a.hi * b.lo + a.lo * b.hi;
    return r;
}

static U128 u128_add(U128 a, U128 b)
{
    U128 r;
    r.lo = a.lo + b.lo;
    r.hi = a.hi + b.hi + (r.lo < a.lo);
    return r;
}

typedef struct {
    U128 state, inc;
} Pcg64;

static uint64_t pcg64_next(Pcg64 *g)
{
    uint64_t x;
    unsigned rot;
    g->state = u128_add(u128_mul(g->state, PCG_MUL), g->inc); /* step first ... */
    x = g->state.hi ^ g->state.lo;                              /* ... then XSL-RR */
    rot = (unsigned)(g->state.hi >> 58);
    return rot ? (x >> rot) | (x << (64 - rot)) : x;
}

/* A decimal string below 2^128 (golden.json's pcg64.state, pcg64.inc). */
static const char *u128_parse(const char *s, U128 *out)
{
    Big b;
    size_t i;
    big_init(&b);
    if (!s || !big_from_dec(&b, s, strlen(s))) {
        big_free(&b);
        return "not a decimal string";
    }
    if (big_bits(&b) > 128) {
        big_free(&b);
        return "does not fit in 128 bits";
    }
    out->hi = out->lo = 0;
    for (i = 0; i < b.n; i++) {
        if (i < 2)
            out->lo |= (uint64_t)b.d[i] << (32 * i);
        else
            out->hi |= (uint64_t)b.d[i] << (32 * (i - 2));
    }
    big_free(&b);
    return NULL;
}

static void u128_text(Buf *out, U128 v)
{
    Big b;
    big_init(&b);
    big_set_u64(&b, v.hi);
    big_shl(&b, &b, 64);
    {
        Big lo;
        big_init(&lo);
        big_set_u64(&lo, v.lo);
        big_add(&b, &b, &lo);
        big_free(&lo);
    }
    big_to_dec(out, &b);
    big_free(&b);
}

/* R12: k = floor(u n) computed exactly as (b n) >> 53, b < 2^53. */
static uint64_t removal_index(uint64_t b, uint64_t n)
{
    U128 p = mul64(b, n);
    return (p.hi << 11) | (p.lo >> 53);
}

static const double TWO_M53 = 1.0 / 9007199254740992.0; /* 2^-53, exact */

/* ============================================= 6 states and the canonical hash */

typedef struct {
    int64_t id, r;
    Dy c[6]; /* Px Py Qx Qy Rx Ry */
    int has_cons;
    int64_t cons[3]; /* D, L, R; -1 the floor (R9) */
} Tri;

typedef struct {
    int64_t W, H, next_id;
    size_t n, cap;
    Tri *t; /* ascending id */
    char sha[65];
    int has_sha;
    int64_t drawn; /* rng.drawn, or -1 */
} State;

static void tri_init(Tri *t)
{
    int i;
    memset(t, 0, sizeof *t);
    for (i = 0; i < 6; i++)
        dy_init(&t->c[i]);
}

static void tri_free(Tri *t)
{
    int i;
    for (i = 0; i < 6; i++)
        dy_free(&t->c[i]);
}

static void state_free(State *s)
{
    size_t i;
    for (i = 0; i < s->n; i++)
        tri_free(&s->t[i]);
    free(s->t);
    memset(s, 0, sizeof *s);
}

/* Append (ids only grow: R4, R5 give a new triangle the largest id). */
static Tri *state_append(State *s)
{
    if (s->n == s->cap) {
        s->cap = s->cap ? s->cap * 2 : 64;
        s->t = xrealloc(s->t, s->cap * sizeof *s->t);
    }
    tri_init(&s->t[s->n]);
    return &s->t[s->n++];
}

static long state_find(const State *s, int64_t id)
{
    size_t lo = 0, hi = s->n;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (s->t[mid].id == id)
            return (long)mid;
        if (s->t[mid].id < id)
            lo = mid + 1;
        else
            hi = mid;
    }
    return -1;
}

static void state_remove_at(State *s, size_t k)
{
    tri_free(&s->t[k]);
    memmove(&s->t[k], &s->t[k + 1], (s->n - k - 1) * sizeof *s->t);
    s->n--;
}

/* R20: one line per triangle in ascending id, "<id> <r> Px Py Qx Qy Rx Ry\n",
 * single spaces, every coordinate the reduced num/den. */
static void canonical_text(const State *s, Buf *out)
{
    size_t i;
    int k;
    buf_put(out, "", 0);
    for (i = 0; i < s->n; i++) {
        buf_int(out, (long long)s->t[i].id);
        buf_puts(out, " ");
        buf_int(out, (long long)s->t[i].r);
        for (k = 0; k < 6; k++) {
            buf_puts(out, " ");
            dy_text(out, &s->t[i].c[k]);
        }
        buf_puts(out, "\n");
    }
}

static void state_hash(const State *s, char out[65])
{
    Buf b = {NULL, 0, 0};
    canonical_text(s, &b);
    sha256_hex(b.s, b.n, out);
    free(b.s);
}

/* Parse the rows [id, r, Px, Py, Qx, Qy, Rx, Ry] (ascending id) into s. */
static void parse_rows(State *s, const JV *rows, const char *where)
{
    size_t i;
    int k;
    if (!rows || rows->t != J_ARR)
        die("%s: \"triangles\" is missing or not a list", where);
    for (i = 0; i < rows->n; i++) {
        const JV *row = &rows->items[i];
        Tri *t;
        int64_t id, r;
        if (row->t != J_ARR || row->n != 8 || !jint(&row->items[0], &id) || !jint(&row->items[1], &r) || id < 0)
            die("%s: triangle row %lu is not [id, r, Px, Py, Qx, Qy, Rx, Ry]", where, (unsigned long)i);
        if (s->n && id <= s->t[s->n - 1].id)
            die("%s: triangle %lld is not in ascending id order", where, (long long)id);
        t = state_append(s);
        t->id = id;
        t->r = r;
        for (k = 0; k < 6; k++) {
            const char *txt = jstr(&row->items[2 + k]), *err;
            if (!txt)
                die("%s: triangle %lld: coordinate %d is not a \"num/den\" string", where, (long long)id, k);
            err = dy_parse(&t->c[k], txt);
            if (err)
                die("%s: triangle %lld: coordinate \"%s\": %s", where, (long long)id, txt, err);
        }
    }
}

/* A triclast-state file (docs/formats.md), or exit 2. */
static void load_state(const char *path, State *s)
{
    JV v, *c;
    const char *fmt;
    int64_t ver, x;
    size_t i;
    memset(s, 0, sizeof *s);
    s->drawn = -1;
    load_json(path, &v);
    fmt = jstr(jget(&v, "format"));
    if (!fmt || strcmp(fmt, "triclast-state") != 0 || !jint(jget(&v, "version"), &ver) || ver != 1)
        die("%s: not a triclast-state version 1 file", path);
    if (jget(&v, "contract") && (!jint(jget(&v, "contract"), &x) || x != 1))
        die("%s: follows a model contract other than 1", path);
    if (!jint(jget(&v, "width"), &s->W) || !jint(jget(&v, "height"), &s->H))
        die("%s: \"width\" or \"height\" is missing or not an integer", path);
    if (s->W < 2 || s->W > 0x7fffffff)
        die("%s: width %lld is outside [2, 2^31) (R3; this client divides by W in 32 bits)", path, (long long)s->W);
    parse_rows(s, jget(&v, "triangles"), path);
    if (!jint(jget(&v, "next_id"), &s->next_id))
        s->next_id = s->n ? s->t[s->n - 1].id + 1 : 0;
    c = jget(&v, "constraints");
    if (c && c->t == J_OBJ) {
        for (i = 0; i < c->n; i++) {
            char *end;
            long long id = strtoll(c->keys[i], &end, 10);
            long k = *end ? -1 : state_find(s, id);
            const JV *a = &c->items[i];
            if (k < 0 || a->t != J_ARR || a->n != 3 || !jint(&a->items[0], &s->t[k].cons[0]) ||
                !jint(&a->items[1], &s->t[k].cons[1]) || !jint(&a->items[2], &s->t[k].cons[2]))
                die("%s: constraints of \"%s\" are not [D, L, R] of an existing triangle", path, c->keys[i]);
            s->t[k].has_cons = 1;
        }
    }
    if (jstr(jget(&v, "sha256")) && strlen(jstr(jget(&v, "sha256"))) == 64) {
        memcpy(s->sha, jstr(jget(&v, "sha256")), 65);
        s->has_sha = 1;
    }
    if (!jint(jget(jget(&v, "rng"), "drawn"), &s->drawn))
        s->drawn = -1;
    jfree(&v);
}

/* ============================ 7 the geometry of the log: R3, R4, R5, R6 */

/* R3: shift the triangle by a whole multiple of W so that 0 <= P.x < W. */
static void normalise(Tri *t, int64_t W)
{
    Big k;
    Dy shift;
    int i;
    big_init(&k);
    big_shr_floor(&k, &t->c[0].n, t->c[0].e); /* floor(P.x) */
    big_floordiv_small(&k, &k, (uint32_t)W);  /* floor(P.x / W) */
    if (!big_is_zero(&k)) {
        dy_init(&shift);
        big_copy(&shift.n, &k);
        shift.n.neg = 0;
        mag_mul_add_small(&shift.n, (uint32_t)W, 0); /* |k| W */
        shift.n.neg = k.neg;
        for (i = 0; i < 6; i += 2)
            dy_addsub(&t->c[i], &t->c[i], &shift, -1);
        dy_free(&shift);
    }
    big_free(&k);
}

/* R6: the move s * dir, dir D = (0, -1), L = (-1, -1), R = (+1, -1). */
static void move(Tri *t, char dir, const Dy *s)
{
    int i;
    for (i = 0; i < 6; i += 2) {
        if (dir == 'L')
            dy_addsub(&t->c[i], &t->c[i], s, -1);
        else if (dir == 'R')
            dy_addsub(&t->c[i], &t->c[i], s, +1);
        dy_addsub(&t->c[i + 1], &t->c[i + 1], s, -1);
    }
}

/* R4: M = (Q + R) / 2; A = (M, P, Q), B = (M, R, P), generation r + 1. */
static void split(const Tri *t, Tri *a, Tri *b)
{
    Dy m[2];
    int i;
    for (i = 0; i < 2; i++) {
        dy_init(&m[i]);
        dy_addsub(&m[i], &t->c[2 + i], &t->c[4 + i], +1);
        dy_half(&m[i], &m[i]);
    }
    for (i = 0; i < 2; i++) {
        dy_copy(&a->c[i], &m[i]);         /* A: P = M */
        dy_copy(&a->c[2 + i], &t->c[i]);  /*    Q = parent's P */
        dy_copy(&a->c[4 + i], &t->c[2 + i]); /* R = parent's Q */
        dy_copy(&b->c[i], &m[i]);         /* B: P = M */
        dy_copy(&b->c[2 + i], &t->c[4 + i]); /* Q = parent's R */
        dy_copy(&b->c[4 + i], &t->c[i]);  /*    R = parent's P */
        dy_free(&m[i]);
    }
    a->r = b->r = t->r + 1;
}

/* R5: the two halves of square [i, i+1] x [j, j+1] for pattern '/' or '\\'. */
static void square_halves(int64_t i, int64_t j, char pattern, int64_t out[2][6])
{
    static const int slash[2][6] = {{1, 0, 1, 1, 0, 0}, {0, 1, 0, 0, 1, 1}};
    static const int back[2][6] = {{0, 0, 1, 0, 0, 1}, {1, 1, 0, 1, 1, 0}};
    const int (*p)[6] = pattern == '/' ? slash : back;
    int h, k;
    for (h = 0; h < 2; h++)
        for (k = 0; k < 6; k++)
            out[h][k] = (k % 2 ? j : i) + p[h][k];
}

/* =============================================== 8 checking a golden folder */

typedef struct {
    int64_t event, b, subject, outcome;
} RemovalDraw;

static char *hex12(const char *h) /* the first 12 hex digits, for messages */
{
    static char s[4][13];
    static int k;
    k = (k + 1) % 4;
    memcpy(s[k], h, 12);
    s[k][12] = '\0';
    return s[k];
}

/* The first triangle where two states differ, as a short message. */
static void first_difference(const State *a, const State *b, char *msg, size_t len)
{
    size_t i, n = a->n < b->n ? a->n : b->n;
    int k;
    for (i = 0; i < n; i++) {
        if (a->t[i].id != b->t[i].id) {
            snprintf(msg, len, "triangle %lld in the replay, %lld in the file", (long long)a->t[i].id, (long long)b->t[i].id);
            return;
        }
        for (k = 0; k < 6; k++)
            if (!dy_eq(&a->t[i].c[k], &b->t[i].c[k])) {
                Buf x = {NULL, 0, 0}, y = {NULL, 0, 0};
                dy_text(&x, &a->t[i].c[k]);
                dy_text(&y, &b->t[i].c[k]);
                snprintf(msg, len, "triangle %lld: %c%c = %s in the replay, %s in the file", (long long)a->t[i].id,
                         "PQR"[k / 2], "xy"[k % 2], x.s, y.s);
                free(x.s);
                free(y.s);
                return;
            }
        if (a->t[i].r != b->t[i].r) {
            snprintf(msg, len, "triangle %lld: generation %lld in the replay, %lld in the file", (long long)a->t[i].id,
                     (long long)a->t[i].r, (long long)b->t[i].r);
            return;
        }
    }
    if (a->n != b->n)
        snprintf(msg, len, "%lu triangles in the replay, %lu in the file", (unsigned long)a->n, (unsigned long)b->n);
    else
        snprintf(msg, len, "no triangle differs");
}

/* Note an inconsistent event: the first one is kept for the report. */
static long n_bad_events;
static char first_bad[400];
static void bad_event(long index, const char *fmt, ...);

/* A split event's "vertices" [[Px, Py, Qx, Qy, Rx, Ry] of A, the same of B] against the children the
 * replay made (R4, normalised by R3); nothing to check when the event has none (format version 1). */
static void check_vertices(long index, const JV *v, const Tri *a, const Tri *b, const char *path, long line)
{
    const Tri *kids[2];
    size_t h, k;
    int differ = 0;
    kids[0] = a;
    kids[1] = b;
    if (!v)
        return;
    if (v->t != J_ARR || v->n != 2)
        die("%s line %ld: \"vertices\" is not [[6 coordinates of A], [6 of B]]", path, line);
    for (h = 0; h < 2; h++) {
        const JV *c = &v->items[h];
        if (c->t != J_ARR || c->n != 6)
            die("%s line %ld: \"vertices\" is not [[6 coordinates of A], [6 of B]]", path, line);
        for (k = 0; k < 6; k++) {
            Dy x;
            const char *e;
            dy_init(&x);
            if (!jstr(&c->items[k]) || (e = dy_parse(&x, jstr(&c->items[k]))) != NULL)
                die("%s line %ld: \"vertices\" holds %s, not \"num/den\"", path, line,
                    jstr(&c->items[k]) ? jstr(&c->items[k]) : "a non-string");
            if (!differ && !dy_eq(&x, &kids[h]->c[k])) {
                Buf t = {NULL, 0, 0};
                dy_text(&t, &kids[h]->c[k]);
                bad_event(index, "split into %lld, %lld: child %c has %c%c = %s in the replay (R4), the event says %s",
                          (long long)a->id, (long long)b->id, h ? 'B' : 'A', "PQR"[k / 2], "xy"[k % 2], t.s,
                          jstr(&c->items[k]));
                free(t.s);
                differ = 1;
            }
            dy_free(&x);
        }
    }
}

static void bad_event(long index, const char *fmt, ...)
{
    va_list ap;
    if (n_bad_events++ == 0) {
        int n = snprintf(first_bad, sizeof first_bad, "event %ld: ", index);
        va_start(ap, fmt);
        vsnprintf(first_bad + n, sizeof first_bad - (size_t)n, fmt, ap);
        va_end(ap);
    }
}

static int check_golden(const char *dir)
{
    JV man, *files, *snaps, *pcg, *run, *scene_pattern;
    char *path, hash[65];
    const char *fmt, *err, *pat;
    int64_t ver, con, run_draws = -1, run_events = -1;
    size_t i, k;
    char pattern = '/';
    Pcg64 g;
    JL jl;
    JV line;
    RemovalDraw *rem = NULL;
    size_t n_rem = 0, cap_rem = 0, next_rem = 0;
    int64_t *draw_event = NULL;
    size_t n_draws = 0, cap_draws = 0;
    State st;
    long index, n_moves = 0, n_splits = 0, n_adds = 0, n_removes = 0, n_rests = 0, removal_fail = 0;
    char removal_msg[300] = "";

    /* ---- the manifest */
    path = path_join(dir, "golden.json");
    load_json(path, &man);
    fmt = jstr(jget(&man, "format"));
    if (!fmt || strcmp(fmt, "triclast-golden") != 0 || !jint(jget(&man, "version"), &ver))
        die("%s: not a triclast-golden manifest", path);
    if (ver != 1 && ver != 2)
        die("%s: golden format version %lld; this client reads versions 1 and 2", path, (long long)ver);
    if (!jint(jget(&man, "contract"), &con) || con != 1)
        die("%s: follows a model contract other than 1", path);
    free(path);
    run = jget(&man, "run");
    jint(jget(run, "draws"), &run_draws);
    jint(jget(run, "events"), &run_events);
    snaps = jget(&man, "snapshots");
    if (!snaps || snaps->t != J_ARR)
        die("%s/golden.json: \"snapshots\" is missing", dir);
    scene_pattern = jget(jget(jget(&man, "scene"), "sample"), "pattern");
    pat = jstr(scene_pattern);
    if (pat) {
        if (strcmp(pat, "/") != 0 && strcmp(pat, "\\") != 0)
            die("%s/golden.json: scene.sample.pattern \"%s\" is neither \"/\" nor \"\\\"", dir, pat);
        pattern = pat[0];
    }
    report(1, "manifest: %s/golden.json: triclast-golden version %lld, contract 1, %s", dir, (long long)ver,
           jstr(jget(&man, "name")) ? jstr(jget(&man, "name")) : "(no name)");

    /* ---- the SHA-256 of every listed file */
    files = jget(&man, "files");
    if (!files || files->t != J_OBJ)
        die("%s/golden.json: \"files\" is missing", dir);
    {
        long bad = 0;
        char msg[300] = "";
        for (i = 0; i < files->n; i++) {
            const char *rel = files->keys[i], *want = jstr(&files->items[i]);
            size_t len;
            char *data;
            if (rel[0] == '/' || strstr(rel, ".."))
                die("%s/golden.json: file name \"%s\" leaves the folder", dir, rel);
            path = path_join(dir, rel);
            data = read_file(path, &len);
            if (!data)
                die("cannot read %s: %s", path, strerror(errno));
            sha256_hex(data, len, hash);
            if (!want || strcmp(hash, want) != 0) {
                if (!bad++)
                    snprintf(msg, sizeof msg, "%s: sha256 %s... != recorded %.12s...", rel, hex12(hash), want ? want : "(none)");
            }
            free(data);
            free(path);
        }
        if (bad)
            report(0, "files: %ld of %lu differ from golden.json; first %s", bad, (unsigned long)files->n, msg);
        else
            report(1, "files: %lu SHA-256 checksums match golden.json", (unsigned long)files->n);
    }

    /* ---- the stream (R14): PCG64 from the manifest against every b of the tape */
    pcg = jget(&man, "pcg64");
    {
        const char *s_state = jstr(jget(pcg, "state")), *s_inc = jstr(jget(pcg, "inc"));
        int have = s_state && s_inc;
        long bad = 0;
        char msg[300] = "";
        if (have) {
            if ((err = u128_parse(s_state, &g.state)) != NULL)
                die("%s/golden.json: pcg64.state: %s", dir, err);
            if ((err = u128_parse(s_inc, &g.inc)) != NULL)
                die("%s/golden.json: pcg64.inc: %s", dir, err);
            if (!(g.inc.lo & 1))
                die("%s/golden.json: pcg64.inc is even; it must be the odd increment", dir);
        }
        path = path_join(dir, "tape.jsonl");
        jl_open(&jl, path);
        while (jl_next(&jl, &line)) {
            int64_t idx, b, ev = -1, subject, outcome;
            const char *purpose = jstr(jget(&line, "purpose"));
            JV *u = jget(&line, "u");
            if (!jint(jget(&line, "i"), &idx) || !jint(jget(&line, "b"), &b) || !purpose)
                die("%s line %ld: a draw needs integer \"i\", \"b\" and a \"purpose\"", path, jl.line);
            jint(jget(&line, "event"), &ev);
            if (have) {
                uint64_t raw = pcg64_next(&g), mine = raw >> 11;
                if (idx != jl.line || (uint64_t)b != mine) {
                    if (!bad++)
                        snprintf(msg, sizeof msg, "draw %ld: PCG64 gives b = %llu, the tape has i = %lld, b = %lld", jl.line,
                                 (unsigned long long)mine, (long long)idx, (long long)b);
                }
            }
            if (u && (u->t != J_NUM || strtod(u->s, NULL) != (double)b * TWO_M53)) {
                if (!bad++)
                    snprintf(msg, sizeof msg, "draw %ld: u = %s is not b * 2^-53 for b = %lld", jl.line, u->s, (long long)b);
            }
            if (n_draws == cap_draws) {
                cap_draws = cap_draws ? cap_draws * 2 : 1024;
                draw_event = xrealloc(draw_event, cap_draws * sizeof *draw_event);
            }
            draw_event[n_draws++] = ev;
            if (strcmp(purpose, "remove") == 0) {
                if (!jint(jget(&line, "subject"), &subject) || !jint(jget(&line, "outcome"), &outcome))
                    die("%s line %ld: a removal draw needs integer \"subject\" (n) and \"outcome\" (the id)", path, jl.line);
                if (n_rem == cap_rem) {
                    cap_rem = cap_rem ? cap_rem * 2 : 256;
                    rem = xrealloc(rem, cap_rem * sizeof *rem);
                }
                rem[n_rem].event = ev;
                rem[n_rem].b = b;
                rem[n_rem].subject = subject;
                rem[n_rem].outcome = outcome;
                n_rem++;
            }
            jfree(&line);
        }
        jl_close(&jl);
        free(path);
        if (run_draws >= 0 && (size_t)run_draws != n_draws && !bad++)
            snprintf(msg, sizeof msg, "the tape has %lu draws, golden.json run.draws says %lld", (unsigned long)n_draws,
                     (long long)run_draws);
        if (!have && !bad)
            /* a scripted stream (triclast.rng.ReplayStream): the tape is the stream; an engine takes its draws from it */
            report(1, "stream: %lu draws of a scripted stream (pcg64 is null: the tape is the stream), each u = b * 2^-53",
                   (unsigned long)n_draws);
        else if (bad)
            report(0, "stream: %ld of %lu draws differ; first %s", bad, (unsigned long)n_draws, msg);
        else
            report(1, "stream: %lu draws match (PCG64 from golden.json, b = raw >> 11, u = b * 2^-53)", (unsigned long)n_draws);
    }

    /* ---- the canonical hash (R20) of every state file */
    {
        const char *names[2] = {"start.json", "state.json"};
        const char *run_sha = jstr(jget(run, "sha256"));
        for (i = 0; i < snaps->n + 2; i++) {
            const char *rel, *also = NULL;
            State s;
            if (i == 0)
                rel = names[0];
            else if (i == snaps->n + 1) {
                rel = names[1];
                also = run_sha;
            } else {
                rel = jstr(jget(&snaps->items[i - 1], "file"));
                also = jstr(jget(&snaps->items[i - 1], "sha256"));
                if (!rel)
                    die("%s/golden.json: snapshot %lu has no \"file\"", dir, (unsigned long)(i - 1));
            }
            path = path_join(dir, rel);
            load_state(path, &s);
            state_hash(&s, hash);
            if (!s.has_sha)
                report(0, "hash %s: the file records no sha256", rel);
            else if (strcmp(hash, s.sha) != 0)
                report(0, "hash %s: canonical hash %s... != the file's sha256 %s...", rel, hex12(hash), hex12(s.sha));
            else if (also && strcmp(hash, also) != 0)
                report(0, "hash %s: canonical hash %s... != golden.json's %.12s...", rel, hex12(hash), also);
            else
                report(1, "hash %s: %s... (R20, %lu triangles)%s", rel, hex12(hash), (unsigned long)s.n,
                       also ? " = golden.json" : "");
            state_free(&s);
            free(path);
        }
    }

    /* ---- the replay of events.jsonl from start.json */
    path = path_join(dir, "start.json");
    load_state(path, &st);
    free(path);
    for (i = 0; i < st.n; i++)
        st.t[i].has_cons = 0; /* recorded by the replay's rest events only */
    path = path_join(dir, "events.jsonl");
    jl_open(&jl, path);
    n_bad_events = 0;
    for (index = 0;; index++) {
        int more;
        const char *kind;
        int64_t id = -1;
        long at;
        /* snapshots taken after `index` events */
        for (i = 0; i < snaps->n; i++) {
            const JV *sn = &snaps->items[i];
            int64_t ev, draws = -1;
            const char *step = jstr(jget(sn, "step")), *rel = jstr(jget(sn, "file"));
            State f;
            long ncons = 0, badcons = 0;
            char msg[300] = "";
            size_t drawn_before = 0;
            if (!jint(jget(sn, "event"), &ev))
                die("%s/golden.json: snapshot %lu has no integer \"event\"", dir, (unsigned long)i);
            if (ev != index)
                continue;
            jint(jget(sn, "draws"), &draws);
            {
                char *sp = path_join(dir, rel);
                load_state(sp, &f);
                free(sp);
            }
            state_hash(&st, hash);
            for (k = 0; k < n_draws; k++)
                if (draw_event[k] >= 0 && draw_event[k] < index)
                    drawn_before++;
            for (k = 0; k < st.n; k++) {
                long j = state_find(&f, st.t[k].id);
                if (!st.t[k].has_cons)
                    continue;
                ncons++;
                if (j < 0 || !f.t[j].has_cons || memcmp(f.t[j].cons, st.t[k].cons, sizeof st.t[k].cons) != 0) {
                    if (!badcons++)
                        snprintf(msg, sizeof msg, "triangle %lld rested with [%lld, %lld, %lld], the file differs",
                                 (long long)st.t[k].id, (long long)st.t[k].cons[0], (long long)st.t[k].cons[1],
                                 (long long)st.t[k].cons[2]);
                }
            }
            if (!f.has_sha || strcmp(hash, f.sha) != 0) {
                first_difference(&st, &f, msg, sizeof msg);
                report(0, "snapshot %s at event %ld: replayed hash %s... != recorded %.12s...; %s", step, index, hex12(hash),
                       f.has_sha ? f.sha : "(none)", msg);
            } else if (badcons)
                report(0, "snapshot %s at event %ld: %ld of %ld recorded constraints differ (R9); first %s", step, index,
                       badcons, ncons, msg);
            else if (st.next_id != f.next_id)
                report(0, "snapshot %s at event %ld: next id %lld in the replay, %lld in the file", step, index,
                       (long long)st.next_id, (long long)f.next_id);
            else if ((draws >= 0 && (size_t)draws != drawn_before) || (f.drawn >= 0 && (size_t)f.drawn != drawn_before))
                report(0, "snapshot %s at event %ld: %lu draws belong to earlier events, the snapshot says %lld", step, index,
                       (unsigned long)drawn_before, (long long)(draws >= 0 ? draws : f.drawn));
            else
                report(1, "snapshot %s at event %ld: replayed hash %s... = recorded (%lu triangles, %ld constraints, %lu draws)",
                       step, index, hex12(hash), (unsigned long)st.n, ncons, (unsigned long)drawn_before);
            state_free(&f);
        }
        more = jl_next(&jl, &line);
        if (!more)
            break;
        kind = jstr(jget(&line, "k"));
        if (!kind)
            die("%s line %ld: no \"k\"", jl.path, jl.line);
        if (jget(&line, "id") && !jint(jget(&line, "id"), &id))
            die("%s line %ld: \"id\" is not an integer", jl.path, jl.line);
        at = id >= 0 ? state_find(&st, id) : -1;
        if (strcmp(kind, "remove") == 0) {
            /* R12: the removal draw gives k = (b n) >> 53 in the ascending ids */
            n_removes++;
            if (at < 0)
                bad_event(index, "remove of triangle %lld, which does not exist", (long long)id);
            if (next_rem >= n_rem) {
                if (!removal_fail++)
                    snprintf(removal_msg, sizeof removal_msg, "event %ld removes %lld but the tape has no removal draw left", index,
                             (long long)id);
            } else {
                const RemovalDraw *d = &rem[next_rem++];
                uint64_t kk = removal_index((uint64_t)d->b, (uint64_t)st.n);
                int64_t chosen = kk < st.n ? st.t[kk].id : -1;
                if (d->event != index || d->subject != (int64_t)st.n || chosen != id || d->outcome != id) {
                    if (!removal_fail++)
                        snprintf(removal_msg, sizeof removal_msg,
                                 "event %ld removes %lld; its draw (event %lld, n = %lld, outcome %lld) with b = %lld and "
                                 "n = %lu gives k = %llu, id %lld",
                                 index, (long long)id, (long long)d->event, (long long)d->subject, (long long)d->outcome,
                                 (long long)d->b, (unsigned long)st.n, (unsigned long long)kk, (long long)chosen);
                }
            }
            if (at >= 0)
                state_remove_at(&st, (size_t)at);
        } else if (strcmp(kind, "move") == 0) {
            /* R6 + R3: an exact drop s in D, L or R, then P.x back into [0, W) */
            const char *dname = jstr(jget(&line, "dir")), *drop = jstr(jget(&line, "drop"));
            JV *p = jget(&line, "p");
            Dy s;
            n_moves++;
            dy_init(&s);
            if (!dname || (strcmp(dname, "D") && strcmp(dname, "L") && strcmp(dname, "R")) || !drop)
                die("%s line %ld: a move needs \"dir\" D, L or R and a \"drop\"", jl.path, jl.line);
            if ((err = dy_parse(&s, drop)) != NULL)
                die("%s line %ld: drop \"%s\": %s", jl.path, jl.line, drop, err);
            if (at < 0)
                bad_event(index, "move of triangle %lld, which does not exist", (long long)id);
            else {
                if (s.n.neg || big_is_zero(&s.n))
                    bad_event(index, "move of triangle %lld with drop %s: only positive drops are logged", (long long)id, drop);
                move(&st.t[at], dname[0], &s);
                normalise(&st.t[at], st.W);
                if (p) {
                    Dy px, py;
                    const char *e1, *e2;
                    dy_init(&px);
                    dy_init(&py);
                    if (p->t != J_ARR || p->n != 2 || !jstr(&p->items[0]) || !jstr(&p->items[1]) ||
                        (e1 = dy_parse(&px, jstr(&p->items[0]))) != NULL || (e2 = dy_parse(&py, jstr(&p->items[1]))) != NULL)
                        die("%s line %ld: \"p\" is not [\"num/den\", \"num/den\"]", jl.path, jl.line);
                    if (!dy_eq(&px, &st.t[at].c[0]) || !dy_eq(&py, &st.t[at].c[1])) {
                        Buf a = {NULL, 0, 0};
                        dy_text(&a, &st.t[at].c[0]);
                        buf_puts(&a, ", ");
                        dy_text(&a, &st.t[at].c[1]);
                        bad_event(index, "move of %lld by %s %s gives P = (%s), the event says (%s, %s)", (long long)id, dname,
                                  drop, a.s, jstr(&p->items[0]), jstr(&p->items[1]));
                        free(a.s);
                    }
                    dy_free(&px);
                    dy_free(&py);
                }
            }
            dy_free(&s);
        } else if (strcmp(kind, "rest") == 0) {
            /* R9, R11: the constraints [D, L, R] recorded at rest */
            JV *c = jget(&line, "cons");
            n_rests++;
            if (!c || c->t != J_ARR || c->n != 3)
                die("%s line %ld: a rest needs \"cons\" [D, L, R]", jl.path, jl.line);
            if (at < 0)
                bad_event(index, "rest of triangle %lld, which does not exist", (long long)id);
            else {
                for (k = 0; k < 3; k++)
                    if (!jint(&c->items[k], &st.t[at].cons[k]))
                        die("%s line %ld: \"cons\" holds a non-integer", jl.path, jl.line);
                st.t[at].has_cons = 1;
            }
        } else if (strcmp(kind, "add") == 0) {
            /* R12 + R5: a fresh row of W squares in [0, W] x [H - 1, H], the sample's pattern */
            JV *ids = jget(&line, "ids");
            int64_t col, h, c6[2][6];
            n_adds++;
            if (!ids || ids->t != J_ARR)
                die("%s line %ld: an add needs \"ids\"", jl.path, jl.line);
            if (ids->n != (size_t)(2 * st.W))
                bad_event(index, "a fresh row has 2 W = %lld triangles, the event lists %lu", (long long)(2 * st.W),
                          (unsigned long)ids->n);
            for (col = 0; col < st.W; col++) {
                square_halves(col, st.H - 1, pattern, c6);
                for (h = 0; h < 2; h++) {
                    Tri *t = state_append(&st);
                    size_t pos = (size_t)(2 * col + h);
                    int64_t given;
                    t->id = st.next_id++;
                    t->r = 0;
                    for (k = 0; k < 6; k++)
                        dy_set_int(&t->c[k], c6[h][k]);
                    normalise(t, st.W);
                    if (pos < ids->n && (!jint(&ids->items[pos], &given) || given != t->id))
                        bad_event(index, "the fresh row's triangle %lu takes id %lld (R5), the event says another",
                                  (unsigned long)pos, (long long)t->id);
                }
            }
        } else if (strcmp(kind, "split") == 0) {
            /* R4: children A then B take the next free ids */
            JV *ch = jget(&line, "children");
            int64_t ca, cb;
            n_splits++;
            if (!ch || ch->t != J_ARR || ch->n != 2 || !jint(&ch->items[0], &ca) || !jint(&ch->items[1], &cb))
                die("%s line %ld: a split needs \"children\" [A, B]", jl.path, jl.line);
            if (at < 0)
                bad_event(index, "split of triangle %lld, which does not exist", (long long)id);
            else {
                Tri *a, *b, parent = st.t[at];
                if (ca != st.next_id || cb != st.next_id + 1)
                    bad_event(index, "split of %lld: children are %lld, %lld (the next free ids), the event says %lld, %lld",
                              (long long)id, (long long)st.next_id, (long long)(st.next_id + 1), (long long)ca, (long long)cb);
                /* take the parent out of the array without freeing its coordinates */
                memmove(&st.t[at], &st.t[at + 1], (st.n - (size_t)at - 1) * sizeof *st.t);
                st.n--;
                state_append(&st);
                state_append(&st);
                a = &st.t[st.n - 2]; /* after both appends: the array may have moved */
                b = &st.t[st.n - 1];
                a->id = st.next_id++;
                b->id = st.next_id++;
                split(&parent, a, b);
                normalise(a, st.W);
                normalise(b, st.W);
                tri_free(&parent);
                /* version 2: the event gives the children's vertices, which must be the split's */
                check_vertices(index, jget(&line, "vertices"), a, b, jl.path, jl.line);
            }
        } else if (strcmp(kind, "iteration") && strcmp(kind, "pass") && strcmp(kind, "level")) {
            bad_event(index, "unknown event kind \"%s\"", kind);
        }
        jfree(&line);
    }
    jl_close(&jl);
    free(path);
    if (run_events >= 0 && run_events != index)
        bad_event(index, "the log has %ld events, golden.json run.events says %lld", index, (long long)run_events);

    if (removal_fail)
        report(0, "removals: %ld of %ld disagree with k = (b n) >> 53 (R12); first %s", removal_fail, n_removes, removal_msg);
    else if (next_rem != n_rem)
        report(0, "removals: the tape has %lu removal draws, the log %ld removals", (unsigned long)n_rem, n_removes);
    else
        report(1, "removals: %ld removals are at k = (b n) >> 53 of the ascending ids (R12)", n_removes);
    if (n_bad_events)
        report(0, "events: %ld of %ld inconsistent; first %s", n_bad_events, index, first_bad);
    else
        report(1, "events: %ld replayed (%ld moves, %ld splits, %ld rows added, %ld removals, %ld rests)", index, n_moves,
               n_splits, n_adds, n_removes, n_rests);
    {
        State f;
        path = path_join(dir, "state.json");
        load_state(path, &f);
        free(path);
        state_hash(&st, hash);
        if (!f.has_sha || strcmp(hash, f.sha) != 0) {
            char msg[300];
            first_difference(&st, &f, msg, sizeof msg);
            report(0, "final state at event %ld: replayed hash %s... != state.json's %.12s...; %s", index, hex12(hash),
                   f.has_sha ? f.sha : "(none)", msg);
        } else if (jstr(jget(run, "sha256")) && strcmp(hash, jstr(jget(run, "sha256"))) != 0)
            report(0, "final state at event %ld: replayed hash %s... != golden.json run.sha256", index, hex12(hash));
        else
            report(1, "final state at event %ld: replayed hash %s... = state.json = golden.json run.sha256", index, hex12(hash));
        state_free(&f);
    }
    for (i = 0; i < snaps->n; i++) {
        int64_t ev;
        if (jint(jget(&snaps->items[i], "event"), &ev) && ev > index)
            report(0, "snapshot %s: at event %lld, after the last event (%ld)", jstr(jget(&snaps->items[i], "step")),
                   (long long)ev, index);
    }
    state_free(&st);
    free(rem);
    free(draw_event);
    jfree(&man);
    return n_fail == 0;
}

/* ====================================================== 9 the test vectors */
/* docs/vectors/triclast-vectors.json: PCG64 outputs, canonical texts and
 * hashes, removal indices.  Checked here with the same code as the goldens. */

static int64_t need_int(const JV *v, const char *what)
{
    int64_t x;
    if (!jint(v, &x))
        die("vectors: %s is not an integer", what);
    return x;
}

static int check_vectors(const char *file)
{
    JV v, *cases;
    size_t i, k;
    const char *fmt;
    load_json(file, &v);
    fmt = jstr(jget(&v, "format"));
    if (!fmt || strcmp(fmt, "triclast-vectors") != 0 || need_int(jget(&v, "version"), "version") != 1)
        die("%s: not a triclast-vectors version 1 file", file);

    {   /* the multiplier */
        const char *m = jstr(jget(jget(&v, "pcg64"), "multiplier_decimal"));
        U128 mm;
        if (!m || u128_parse(m, &mm) || mm.hi != PCG_MUL.hi || mm.lo != PCG_MUL.lo)
            report(0, "pcg64 multiplier: the file's multiplier_decimal differs from 0x2360ED051FC65DA44385DF649FCCF645");
        else
            report(1, "pcg64 multiplier: 0x2360ED051FC65DA44385DF649FCCF645");
    }
    cases = jget(jget(&v, "pcg64"), "cases");
    if (!cases || cases->t != J_ARR)
        die("%s: pcg64.cases is missing", file);
    for (i = 0; i < cases->n; i++) {
        const JV *c = &cases->items[i];
        const JV *raw = jget(c, "raw"), *b = jget(c, "b"), *u = jget(c, "u"), *states = jget(c, "states");
        Pcg64 g;
        long bad = 0;
        char msg[300] = "";
        if (u128_parse(jstr(jget(c, "state")), &g.state) || u128_parse(jstr(jget(c, "inc")), &g.inc) || !raw ||
            raw->t != J_ARR || !b || b->t != J_ARR || b->n != raw->n || !u || u->t != J_ARR || u->n != raw->n)
            die("%s: pcg64 case %lu needs state, inc, raw, b, u", file, (unsigned long)i);
        for (k = 0; k < raw->n; k++) {
            uint64_t r = pcg64_next(&g);
            char t[32];
            snprintf(t, sizeof t, "%llu", (unsigned long long)r);
            if (states && k < states->n) {
                Buf s = {NULL, 0, 0};
                u128_text(&s, g.state);
                if (!jstr(&states->items[k]) || strcmp(s.s, jstr(&states->items[k])) != 0) {
                    if (!bad++)
                        snprintf(msg, sizeof msg, "state after step %lu is %s", (unsigned long)k + 1, s.s);
                }
                free(s.s);
            }
            if (!jstr(&raw->items[k]) || strcmp(t, jstr(&raw->items[k])) != 0 ||
                need_int(&b->items[k], "b") != (int64_t)(r >> 11) || u->items[k].t != J_NUM ||
                strtod(u->items[k].s, NULL) != (double)(r >> 11) * TWO_M53) {
                if (!bad++)
                    snprintf(msg, sizeof msg, "output %lu is raw %s", (unsigned long)k, t);
            }
        }
        if (bad)
            report(0, "pcg64 seed %lld: %ld mismatches; first %s", (long long)need_int(jget(c, "seed"), "seed"), bad, msg);
        else
            report(1, "pcg64 seed %lld: %lu outputs (raw, b, u) match", (long long)need_int(jget(c, "seed"), "seed"),
                   (unsigned long)raw->n);
    }

    cases = jget(jget(&v, "canonical"), "cases");
    if (!cases || cases->t != J_ARR)
        die("%s: canonical.cases is missing", file);
    for (i = 0; i < cases->n; i++) {
        const JV *c = &cases->items[i];
        const char *name = jstr(jget(c, "name")), *text = jstr(jget(c, "text")), *sha = jstr(jget(c, "sha256"));
        State s;
        Buf t = {NULL, 0, 0};
        char h[65];
        memset(&s, 0, sizeof s);
        if (!name || !text || !sha)
            die("%s: canonical case %lu needs name, text, sha256", file, (unsigned long)i);
        parse_rows(&s, jget(c, "triangles"), file);
        canonical_text(&s, &t);
        sha256_hex(t.s, t.n, h);
        if (strcmp(t.s, text) != 0)
            report(0, "canonical \"%s\": the text from the rows differs from the file's text", name);
        else if (strcmp(h, sha) != 0)
            report(0, "canonical \"%s\": sha256 %s != %s", name, h, sha);
        else
            report(1, "canonical \"%s\": %lu triangles, sha256 %s...", name, (unsigned long)s.n, hex12(h));
        free(t.s);
        state_free(&s);
    }

    cases = jget(jget(&v, "removal"), "cases");
    if (!cases || cases->t != J_ARR)
        die("%s: removal.cases is missing", file);
    {
        long bad = 0, rounded = 0;
        char msg[200] = "";
        for (i = 0; i < cases->n; i++) {
            const JV *c = &cases->items[i];
            int64_t b = need_int(jget(c, "b"), "b"), n = need_int(jget(c, "n"), "n"), k2 = need_int(jget(c, "k"), "k");
            uint64_t mine = removal_index((uint64_t)b, (uint64_t)n);
            if (mine != (uint64_t)k2 && !bad++)
                snprintf(msg, sizeof msg, "b = %lld, n = %lld: k = %llu, the file says %lld", (long long)b, (long long)n,
                         (unsigned long long)mine, (long long)k2);
            if ((double)b * TWO_M53 * (double)n >= (double)(mine + 1))
                rounded++; /* floor(u n) in float64 would be wrong here */
        }
        if (bad)
            report(0, "removal: %ld of %lu cases differ; first %s", bad, (unsigned long)cases->n, msg);
        else
            report(1, "removal: %lu cases of k = (b n) >> 53 match (%ld where u * n in float64 rounds up)",
                   (unsigned long)cases->n, rounded);
    }
    jfree(&v);
    return n_fail == 0;
}

/* ===================================================================== 10 main */

int main(int argc, char **argv)
{
    int ok;
    if (argc == 3 && strcmp(argv[1], "--vectors") == 0)
        ok = check_vectors(argv[2]);
    else if (argc == 2 && argv[1][0] != '-')
        ok = check_golden(argv[1]);
    else {
        fprintf(stderr, "usage: triclast-ref GOLDEN_DIR | triclast-ref --vectors FILE.json\n");
        return 2;
    }
    if (ok)
        printf("ok   all %d checks passed\n", n_ok);
    else
        printf("FAIL %d of %d checks failed\n", n_fail, n_ok + n_fail);
    return ok ? 0 : 1;
}
