#pragma once
#include <stdio.h>
enum { osyslogERROR = 3 };
inline void hakobuShimSyslog(int, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
inline void hakobuShimSyslog(int, const char*, ...) {}
#define OSYSLOG1(args) hakobuShimSyslog args
#define OSYSPRINT(args) printf args
#define OSYSDEBUG(args) ((void)0)
