/* A qemu-user TCG plugin that counts the guest (aarch64) instructions a run
 * executes, over all threads, and writes the total at exit: instruction
 * counts per frame for the Pi build (scripts/count-insns-arm64), since
 * emulator timings say nothing about a Pi and valgrind does not run arm64
 * code on amd64. Each translated block adds its instruction count every time
 * it runs (an atomic add: the EPF and EVO pipelines are threaded).
 *
 * Only the few plugin API calls used are declared here (QEMU's plugin API
 * version 1, as in Debian 12's qemu-user 7.2), so no QEMU headers are needed.
 * Build: gcc -O2 -shared -fPIC -o libqemu-insn-count.so qemu-insn-count.c
 * Use:   qemu-aarch64 -plugin ./libqemu-insn-count.so PROGRAM ARGS...
 *        (INSN_COUNT_FILE=path writes the line there instead of stderr) */
#include <inttypes.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

typedef uint64_t qemu_plugin_id_t;
typedef struct qemu_info_t qemu_info_t;
struct qemu_plugin_tb;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t, struct qemu_plugin_tb*);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int, void*);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t, void*);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t, qemu_plugin_vcpu_tb_trans_cb_t);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb*);
void qemu_plugin_register_vcpu_tb_exec_cb(struct qemu_plugin_tb*, qemu_plugin_vcpu_udata_cb_t,
                                          enum qemu_plugin_cb_flags, void*);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t, qemu_plugin_udata_cb_t, void*);

__attribute__((visibility("default"))) int qemu_plugin_version = 1;

static uint64_t total;

static void block_ran(unsigned int vcpu, void* insns) {
  (void)vcpu;
  __atomic_fetch_add(&total, (uint64_t)(uintptr_t)insns, __ATOMIC_RELAXED);
}

static void block_translated(qemu_plugin_id_t id, struct qemu_plugin_tb* tb) {
  (void)id;
  qemu_plugin_register_vcpu_tb_exec_cb(tb, block_ran, QEMU_PLUGIN_CB_NO_REGS,
                                       (void*)(uintptr_t)qemu_plugin_tb_n_insns(tb));
}

static void report(qemu_plugin_id_t id, void* unused) {
  (void)id;
  (void)unused;
  const char* path = getenv("INSN_COUNT_FILE");
  FILE* f = path ? fopen(path, "w") : stderr;
  if (f == NULL) return;
  fprintf(f, "guest instructions: %" PRIu64 "\n", total);
  if (path) fclose(f);
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id,
                                                               const qemu_info_t* info, int argc,
                                                               char** argv) {
  (void)info;
  (void)argc;
  (void)argv;
  qemu_plugin_register_vcpu_tb_trans_cb(id, block_translated);
  qemu_plugin_register_atexit_cb(id, report, NULL);
  return 0;
}
