#!/bin/sh
# Library code never prints (ctest lib_never_prints). Checked on the undefined symbols of each
# object of the archive, by exact name, with the fortified (_FORTIFY_SOURCE=2: __printf_chk,
# __fprintf_chk, ...) and unlocked forms:
#   - no reference to the stdout / stderr streams, which every FILE* write to them needs
#     (fprintf(stderr, ...), fputs(s, stdout), fwrite(..., stdout), putc(c, stderr), ...);
#   - no function that writes to the standard streams or a descriptor by itself: printf,
#     vprintf, dprintf, puts, putchar, perror, psignal, warn/err, error, syslog ... and fdopen
#     (a FILE* on a descriptor such as 1 or 2);
#   - the FILE* writers (fprintf, vfprintf, fputs, fputc, putc, fwrite and their _chk and
#     _unlocked forms) only in an object that opens its own file (references fopen): the model
#     file's writer. sprintf / snprintf write to memory and are allowed.
# write() to the library's own sockets is allowed; write(1, ...) on a literal descriptor is
# beyond what a symbol check sees.
# Usage: check-lib-never-prints.sh LIBRARY.a   Exit status 0 when clean, 1 (naming each
# object and symbol) otherwise, 2 on a usage error.
set -u
[ $# = 1 ] && [ -r "$1" ] || { echo "usage: $0 LIBRARY.a" >&2; exit 2; }
forbidden='stdout stderr _IO_2_1_stdout_ _IO_2_1_stderr_ fdopen
printf vprintf __printf_chk __vprintf_chk
dprintf vdprintf __dprintf_chk __vdprintf_chk
puts putchar putchar_unlocked perror psignal psiginfo
warn warnx vwarn vwarnx err errx verr verrx error error_at_line
herror syslog vsyslog __syslog_chk __vsyslog_chk'
file_writers='fprintf vfprintf __fprintf_chk __vfprintf_chk fputs fputc putc _IO_putc fwrite
fputs_unlocked fputc_unlocked putc_unlocked fwrite_unlocked'
syms=$(nm -A -u "$1") || { echo "check-lib-never-prints: nm failed on $1" >&2; exit 2; }
found=$(printf '%s\n' "$syms" | awk -v list="$forbidden" -v writers="$file_writers" '
    BEGIN {
        n = split(list, f, /[ \n]+/); for (i = 1; i <= n; ++i) if (f[i] != "") bad[f[i]] = 1
        n = split(writers, f, /[ \n]+/); for (i = 1; i <= n; ++i) if (f[i] != "") wr[f[i]] = 1
    }
    {
        s = $NF; sub(/@.*/, "", s)
        if (s in bad) print $1, s
        if (s == "fopen") opens[$1] = 1
        if (s in wr) uses[$1] = uses[$1] " " s
    }
    END { for (o in uses) if (!(o in opens)) print o, uses[o] " (a FILE* writer in an object that opens no file)" }')
if [ -n "$found" ]; then
    printf '%s\n' "$found" | sed 's/^/lib_never_prints: prints: /'
    exit 1
fi
echo "lib_never_prints: $(printf '%s\n' "$syms" | wc -l) undefined symbols, none that prints"
exit 0
