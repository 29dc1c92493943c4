# A VLM planner configuration for a local llama.cpp server (docs/vlm_planner.md).
base_url: http://127.0.0.1:8080/v1
model: qwen2.5-vl-7b-instruct
api_key_env: DECOBENCH_TEST_VLM_KEY
timeout_seconds: 20
max_attempts: 2
total_budget_seconds: 45.5
retry_backoff_seconds: 0
malformed_retries: 0
temperature: 0
max_tokens: 256
cameras: [front, wrist]
