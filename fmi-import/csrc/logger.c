/*
 * The FMI 2.0 logger callback is a C variadic function, which stable Rust
 * cannot define. This shim formats the message here and hands the finished
 * text to a plain (non-variadic) Rust function.
 *
 * The Rust function is reached through the component environment rather than
 * by symbol name, so this object has no link-time dependency on the Rust side.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

/* `message` may be NULL. */
typedef void (*fmi_import_log_sink)(void *env, const char *instance_name, int status,
                                    const char *category, const char *message);

/* The layout of the start of the Rust `LogSink` (which is `#[repr(C)]`). */
struct fmi_import_log_env {
    fmi_import_log_sink sink;
};

/* Most FMU messages are short; only longer ones pay for a heap allocation. */
#define FMI_IMPORT_LOG_STACK_BUFFER 512

void fmi_import_logger(void *env, const char *instance_name, int status,
                       const char *category, const char *message, ...) {
    char stack_buffer[FMI_IMPORT_LOG_STACK_BUFFER];
    char *heap_buffer = NULL;
    const char *text = message;
    va_list args;
    int needed;
    fmi_import_log_sink sink;

    if (env == NULL) {
        /* An FMU that loses its environment still deserves to be heard. */
        fprintf(stderr, "FMU %s logged without its environment: %s\n",
                instance_name ? instance_name : "(null)", message ? message : "(null)");
        return;
    }
    sink = ((const struct fmi_import_log_env *)env)->sink;

    if (message == NULL) {
        sink(env, instance_name, status, category, NULL);
        return;
    }

    va_start(args, message);
    needed = vsnprintf(stack_buffer, sizeof stack_buffer, message, args);
    va_end(args);

    if (needed < 0) {
        /* An unusable format string is still worth seeing verbatim. */
        text = message;
    } else if ((size_t)needed < sizeof stack_buffer) {
        text = stack_buffer;
    } else {
        heap_buffer = malloc((size_t)needed + 1);
        if (heap_buffer != NULL) {
            /* A va_list cannot be reused after vsnprintf, so start over. */
            va_start(args, message);
            vsnprintf(heap_buffer, (size_t)needed + 1, message, args);
            va_end(args);
            text = heap_buffer;
        } else {
            /* Out of memory: a truncated message beats none. */
            text = stack_buffer;
        }
    }

    sink(env, instance_name, status, category, text);
    free(heap_buffer);
}
