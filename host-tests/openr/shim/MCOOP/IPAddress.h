#pragma once
#include <OPENR/OObject.h>
typedef longword IPAddress;
typedef word Port;
const IPAddress IP_ADDR_ANY = 0;
