# plugins are added here
