/*
 * test_yaml_quoted.c -- sp_yaml_scalar, the one reader of scalar text:
 * single-quoted scalars with '' escapes and quoted scalars that span
 * lines are read by Scanplane (libfyaml 0.7.12 leaks when it formats some
 * of them; the ASan tier of the test suite checks leaks), the rest come
 * from libfyaml.  Expected texts are
 * written by hand from YAML 1.2 (7.3.2 single-quoted style, 6.5 line
 * folding); the cases without '' are also compared with libfyaml's own
 * text.  Ends with the issue 13 reproducer as a display value and key.
 */
#include "core/yaml.h"
#include "harness.h"

static sp_context ctx;

/* The text sp_yaml_scalar gives for the value of key "v" in `yaml`. */
static int value_of(const char *yaml, char *out, size_t size, int with_libfyaml_check)
{
    FILE *f = fopen("quoted.yaml", "wb");
    if (!f)
        return -1;
    fputs(yaml, f);
    fclose(f);
    struct fy_document *doc = NULL;
    int rc = -1;
    if (sp_yaml_load(&ctx, "quoted.yaml", &doc) == SP_OK) {
        struct fy_node *n = sp_yaml_lookup(fy_document_root(doc), "v");
        char buf[256];
        size_t len = 0;
        const char *t = sp_yaml_scalar(n, buf, sizeof buf, &len);
        if (t && len + 1 <= size) {
            memcpy(out, t, len);
            out[len] = '\0';
            rc = 0;
        }
        if (t && with_libfyaml_check) {
            size_t l2 = 0;
            const char *t2 = fy_node_get_scalar(n, &l2);
            CHECK_MSG(l2 == len && !memcmp(t, t2, len), "libfyaml says [%.*s]", (int)l2, t2);
        }
        fy_document_destroy(doc);
    }
    remove("quoted.yaml");
    return rc;
}

#define EXPECT(yaml, want, check)                                                        \
    do {                                                                                 \
        char got_[256] = "(no text)";                                                    \
        CHECK_MSG(value_of(yaml, got_, sizeof got_, check) == 0 && !strcmp(got_, want),  \
                  "%s: got [%s], want [%s]", yaml, got_, want);                          \
    } while (0)

TEST(escapes_unescaped_here)
{
    EXPECT("v: 'it''s'\n", "it's", 0);
    EXPECT("v: ''''''''''''\n", "'''''", 0); /* the issue 13 leak */
    EXPECT("v: ''''\n", "'", 0);
    EXPECT("v: 'a''b''c''d''e''f''g'\n", "a'b'c'd'e'f'g", 0);
    EXPECT("v: 'bob''s model.obj'\n", "bob's model.obj", 0);
    EXPECT("v: 'caf\xC3\xA9 ''x'''\n", "caf\xC3\xA9 'x'", 0);
}

TEST(line_folding_with_escapes)
{
    EXPECT("v: 'a''b\n  c'\n", "a'b c", 0);           /* one break: a space */
    EXPECT("v: 'a''b   \n   c  d'\n", "a'b c  d", 0); /* white around it goes */
    EXPECT("v: 'a''\n\n  b'\n", "a'\nb", 0);          /* an empty line: a line feed */
    EXPECT("v: 'a''\n  \n \n  b'\n", "a'\n\nb", 0);   /* white-only lines are empty */
    EXPECT("v: 'x''y\r\n  z'\n", "x'y z", 0);         /* CRLF */
    EXPECT("v: '''\n  '\n", "' ", 0);                 /* a break before the quote */
}

/* Quoted scalars that span lines, read here too (libfyaml leaked on the
 * fuzzers' mixes of CR, LF and blanks); where libfyaml does not leak
 * (these), its text is the same. */
TEST(multi_line_quoted)
{
    EXPECT("v: \"a\\tb\n  c\"\n", "a\tb c", 1);
    EXPECT("v: \"ab\\\n   cd\"\n", "abcd", 1);          /* an escaped line break */
    EXPECT("v: \"ab\\\n\n  cd\"\n", "ab\ncd", 1);       /* ... and an empty line */
    EXPECT("v: \"\\u00e9\\x41\n \\U0001F600\"\n", "\xC3\xA9" "A \xF0\x9F\x98\x80", 1);
    EXPECT("v: \"x \\\" \\\\ \\/\n y\"\n", "x \" \\ / y", 1);
    EXPECT("v: \"p\\N\\_\\L\\P\n q\"\n", "p\xC2\x85\xC2\xA0\xE2\x80\xA8\xE2\x80\xA9 q", 1);
    EXPECT("v: '  \n x'\n", " x", 1);
    EXPECT("v: 'a\r\n\r\n  b'\n", "a\nb", 1);
    /* an escaped blank before a line break stays (libfyaml 0.7.12 gives
     * "ab" and a stray byte here) */
    EXPECT("v: \"a\\ \n b\"\n", "a  b", 0);
    /* the fuzzers' input that leaked, in both quote styles */
    EXPECT("v: ',:\n\r\r\n\r \n\r\r\r \n\r\n\r\r\r \r '\n", ",:\n\n\n\n\n\n\n\n\n\n\n\n\n", 0);
    EXPECT("v: \",:\n\r\r\n\r \n\r\r\r \n\r\n\r\r\r \r \"\n", ",:\n\n\n\n\n\n\n\n\n\n\n\n\n", 0);
}

TEST(other_scalars_from_libfyaml)
{
    EXPECT("v: plain text\n", "plain text", 1);
    EXPECT("v: 'no escape'\n", "no escape", 1);
    EXPECT("v: 'fold\n  ed'\n", "fold ed", 1);
    EXPECT("v: \"it's \\\"x\\\"\"\n", "it's \"x\"", 1);
    EXPECT("v: \"''\"\n", "''", 1); /* '' in double quotes is two quotes */
    EXPECT("v: ''\n", "", 1);
}

/* Too long for the caller's buffer: NULL, not a cut text. */
TEST(too_long)
{
    char yaml[600];
    strcpy(yaml, "v: '");
    size_t at = strlen(yaml);
    for (int i = 0; i < 150; i++) {
        yaml[at++] = 'a';
        yaml[at++] = '\'';
        yaml[at++] = '\'';
    }
    strcpy(yaml + at, "'\n");
    char got[256];
    CHECK(value_of(yaml, got, sizeof got, 0) != 0); /* 300 characters > 255 */
}

/* The reproducer in a display file: a value and a key (no leak under ASan;
 * clear errors). */
TEST(issue_13_leak_reproducer)
{
    sp_display d;
    sp_display_default(&d);
    FILE *f = fopen("leak.yaml", "w");
    fputs("display:\n  samples: ''''''''''''\n", f);
    fclose(f);
    CHECK(sp_display_load(&ctx, &d, "leak.yaml") == SP_ERR_PARSE);
    CHECK_MSG(strstr(ctx.error, "leak.yaml:2:13: 'samples' must be an integer, not the quoted "
                                "string \"'''''\""),
              "got: %s", ctx.error);
    f = fopen("leak.yaml", "w");
    fputs("display:\n  ? ''''''''''''\n  : 1\n", f);
    fclose(f);
    CHECK(sp_display_load(&ctx, &d, "leak.yaml") != SP_OK);
    CHECK_MSG(strstr(ctx.error, "leak.yaml:2:6: display ''''': unknown display key"), "got: %s",
              ctx.error);
    remove("leak.yaml");
}

int main(void)
{
    sp_context_init(&ctx);
    ctx.quiet = 1;
    RUN(escapes_unescaped_here);
    RUN(line_folding_with_escapes);
    RUN(multi_line_quoted);
    RUN(other_scalars_from_libfyaml);
    RUN(too_long);
    RUN(issue_13_leak_reproducer);
    return sp_test_summary();
}
