env_kwargs: null
