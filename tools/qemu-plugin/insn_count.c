/* hakobu's instruction-counting TCG plugin for qemu-user (Debian's qemu 7.2,
 * plugin API version 1).  Debian ships no qemu-plugin.h, so the few entry
 * points used are declared here as that version defines them.
 *
 * Counts every guest instruction executed (an inline add per translated
 * block) and splits the count into stages the guest marks itself with a
 * no-op system call: getpid(MAGIC, stage) -- a1 = 0x48414b42 ("HAKB"),
 * a2 = the stage that starts now (0..15).  Instructions before the first
 * mark belong to stage 0.
 *
 *   qemu-mipsel -plugin ./libhakobu_insn_count.so,out=counts.txt prog ...
 *
 * counts.txt: "stage S insns N marks M" per stage used, then "total N".
 *
 * With pcs=FILE as well, FILE gets one line "ADDRESS INSNS" per translated
 * block start address (hex, instructions executed in blocks starting there,
 * all stages), for a profile by function: tools/qemu-plugin/profile.sh. */
#include <inttypes.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef uint64_t qemu_plugin_id_t;
struct qemu_plugin_tb;
typedef struct qemu_info_t qemu_info_t;   /* not looked into */
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb* tb);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void* userdata);
typedef void (*qemu_plugin_vcpu_syscall_cb_t)(qemu_plugin_id_t id, unsigned int vcpu_index, int64_t num,
                                              uint64_t a1, uint64_t a2, uint64_t a3, uint64_t a4,
                                              uint64_t a5, uint64_t a6, uint64_t a7, uint64_t a8);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb* tb);
uint64_t qemu_plugin_tb_vaddr(const struct qemu_plugin_tb* tb);
void qemu_plugin_register_vcpu_tb_exec_inline(struct qemu_plugin_tb* tb, enum qemu_plugin_op op, void* ptr,
                                              uint64_t imm);
void qemu_plugin_register_vcpu_syscall_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_syscall_cb_t cb);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void* userdata);

__attribute__((visibility("default"))) int qemu_plugin_version = 1;

#define MAGIC 0x48414b42u
#define STAGES 16

static uint64_t total;            /* instructions so far (inline adds) */
static uint64_t last;             /* total at the last mark */
static unsigned stage;            /* the stage running now */
static uint64_t insns[STAGES];
static uint64_t marks[STAGES];
static char out_path[512];
static char pcs_path[512];

/* Block start address -> instructions executed there (open addressing;
 * translation is single-threaded in qemu-user's TCG for one vCPU). */
struct pc_slot {
  uint64_t vaddr;
  uint64_t insns;
  int used;
};
static struct pc_slot* pc_table;
static size_t pc_cap, pc_used;

static uint64_t* pc_counter(uint64_t vaddr) {
  if (pc_used * 2 >= pc_cap) {   /* grow; counters move, so only before use */
    return NULL;
  }
  size_t i = (size_t)((vaddr >> 2) * 0x9E3779B97F4A7C15ull) & (pc_cap - 1);
  while (pc_table[i].used && pc_table[i].vaddr != vaddr) i = (i + 1) & (pc_cap - 1);
  if (!pc_table[i].used) {
    pc_table[i].used = 1;
    pc_table[i].vaddr = vaddr;
    ++pc_used;
  }
  return &pc_table[i].insns;
}

static void on_tb(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, &total, qemu_plugin_tb_n_insns(tb));
  if (pc_table) {
    uint64_t* c = pc_counter(qemu_plugin_tb_vaddr(tb));
    if (c) qemu_plugin_register_vcpu_tb_exec_inline(tb, QEMU_PLUGIN_INLINE_ADD_U64, c, qemu_plugin_tb_n_insns(tb));
  }
}

static void on_syscall(qemu_plugin_id_t id, unsigned int vcpu, int64_t num, uint64_t a1, uint64_t a2,
                       uint64_t a3, uint64_t a4, uint64_t a5, uint64_t a6, uint64_t a7, uint64_t a8) {
  (void)id, (void)vcpu, (void)num, (void)a3, (void)a4, (void)a5, (void)a6, (void)a7, (void)a8;
  if ((uint32_t)a1 != MAGIC || a2 >= STAGES) return;
  insns[stage] += total - last;
  last = total;
  stage = (unsigned)a2;
  ++marks[stage];
}

static void plugin_exit(qemu_plugin_id_t id, void* userdata) {
  (void)id, (void)userdata;
  insns[stage] += total - last;
  last = total;
  FILE* f = out_path[0] ? fopen(out_path, "w") : stderr;
  if (!f) {
    fprintf(stderr, "hakobu insn_count: cannot write %s\n", out_path);
    return;
  }
  for (unsigned s = 0; s < STAGES; ++s)
    if (insns[s] || marks[s]) fprintf(f, "stage %u insns %" PRIu64 " marks %" PRIu64 "\n", s, insns[s], marks[s]);
  fprintf(f, "total %" PRIu64 "\n", total);
  if (f != stderr) fclose(f);
  if (pc_table) {
    FILE* p = fopen(pcs_path, "w");
    if (!p) {
      fprintf(stderr, "hakobu insn_count: cannot write %s\n", pcs_path);
      return;
    }
    for (size_t i = 0; i < pc_cap; ++i)
      if (pc_table[i].used && pc_table[i].insns)
        fprintf(p, "%" PRIx64 " %" PRIu64 "\n", pc_table[i].vaddr, pc_table[i].insns);
    if (pc_used * 2 >= pc_cap) fprintf(stderr, "hakobu insn_count: pc table full, profile incomplete\n");
    fclose(p);
  }
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t* info,
                                                               int argc, char** argv) {
  (void)info;
  for (int i = 0; i < argc; ++i) {
    if (strncmp(argv[i], "out=", 4) == 0) {
      strncpy(out_path, argv[i] + 4, sizeof out_path - 1);
    } else if (strncmp(argv[i], "pcs=", 4) == 0) {
      strncpy(pcs_path, argv[i] + 4, sizeof pcs_path - 1);
    } else {
      fprintf(stderr, "hakobu insn_count: unknown argument '%s' (only out=FILE, pcs=FILE)\n", argv[i]);
      return -1;
    }
  }
  if (pcs_path[0]) {
    pc_cap = (size_t)1 << 20;   /* block starts; a static test binary has far fewer */
    pc_table = calloc(pc_cap, sizeof *pc_table);
    if (!pc_table) {
      fprintf(stderr, "hakobu insn_count: no memory for the pc table\n");
      return -1;
    }
  }
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_tb);
  qemu_plugin_register_vcpu_syscall_cb(id, on_syscall);
  qemu_plugin_register_atexit_cb(id, plugin_exit, NULL);
  return 0;
}
